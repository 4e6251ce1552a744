//! `sweep` and `summarize`: many episodes and their summary.

use super::args::{BallArg, JsonArg, LayoutArg, SeedBase, WorldArg, check_outputs};
use crate::brain::throw::Planner;
use crate::harness::sweep::{self, EpisodeLine, EpisodeWriter, Shard, Summary};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    episodes: u64,
    /// Worker threads (one simulation each).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=256))]
    jobs: u64,
    #[command(flatten)]
    base: SeedBase,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    world: WorldArg,
    #[arg(long, value_enum, default_value_t = Planner::Model)]
    planner: Planner,
    /// Run only the I-th of N disjoint slices (1-based), e.g. 2/8.
    #[arg(long)]
    shard: Option<Shard>,
    /// JSON lines, one per episode.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn sweep(a: SweepArgs) -> anyhow::Result<()> {
    check_outputs(&[a.out.as_deref()], &[])?;
    let episodes = a.episodes as usize;
    let indices = a
        .shard
        .map_or_else(|| (0..episodes).collect(), |s| s.indices(episodes));
    let file = a.out.as_deref().map(EpisodeWriter::create).transpose()?;
    let bar = indicatif::ProgressBar::new(indices.len() as u64);
    let on_done = |line: &EpisodeLine| {
        if let Some(f) = &file {
            f.write(line);
        }
        bar.inc(1);
    };
    let setup = sweep::Setup {
        ball: a.ball.ball,
        layout: a.layout.get(),
        world: a.world.world.clone(),
        planner: a.planner,
    };
    let (base, jobs) = (a.base.seed_base, a.jobs as usize);
    let lines = sweep::run(&setup, base, &indices, jobs, &on_done)?;
    bar.finish_and_clear();
    if let Some(f) = file {
        f.finish()?;
    }
    let summary = Summary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}

#[derive(Debug, Args)]
pub struct SummarizeArgs {
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn summarize(a: SummarizeArgs) -> anyhow::Result<()> {
    let mut lines = Vec::new();
    for f in &a.files {
        lines.extend(sweep::read_episode_lines(f)?);
    }
    let summary = Summary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}
