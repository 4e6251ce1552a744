//! `sweep` and `summarize`: many episodes and their summary.

use super::args::{
    BallArg, JsonArg, LayoutArg, SeedBase, Usage, WorldArg, check_outputs, check_reracks, parse_rerack_count,
};
use crate::brain::throw::Planner;
use crate::harness::game_sweep::{self, GameLine, GameSummary};
use crate::harness::sweep::{self, EpisodeLine, EpisodeWriter, Shard, Summary};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["episodes", "games"])))]
pub struct SweepArgs {
    /// Episodes: one throw each.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    episodes: Option<u64>,
    /// Whole games instead (`beerpong game`), up to --max-throws each.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    games: Option<u64>,
    /// Most throws of a game [default: 30]. (An `Option`, checked in
    /// [`sweep`]: clap's `requires` does not hold inside the group.)
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=200))]
    max_throws: Option<u64>,
    /// Re-rack a game's cups left when this many are left (as `game
    /// --rerack`, e.g. 6,3).
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', value_parser = parse_rerack_count)]
    rerack: Vec<usize>,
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
    if let Some(games) = a.games {
        check_reracks(&a.rerack, a.layout.get())?;
        check_outputs(&[a.out.as_deref()], &[])?;
        return sweep_games(&a, games as usize);
    }
    if !a.rerack.is_empty() {
        return Err(Usage("--rerack re-racks games: it needs --games".into()).into());
    }
    if a.max_throws.is_some() {
        return Err(Usage("--max-throws limits games: it needs --games".into()).into());
    }
    check_outputs(&[a.out.as_deref()], &[])?;
    let episodes = a.episodes.unwrap_or(0) as usize;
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
    let (base, jobs) = (a.base.seed_base, a.jobs as usize);
    let lines = sweep::run(&setup(&a), base, &indices, jobs, &on_done)?;
    bar.finish_and_clear();
    if let Some(f) = file {
        f.finish()?;
    }
    let summary = Summary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}

fn setup(a: &SweepArgs) -> sweep::Setup {
    sweep::Setup {
        ball: a.ball.ball,
        layout: a.layout.get(),
        world: a.world.world.clone(),
        planner: a.planner,
    }
}

/// `sweep --games N`: the games' lines, then their summary.
fn sweep_games(a: &SweepArgs, games: usize) -> anyhow::Result<()> {
    let reracks = check_reracks(&a.rerack, a.layout.get())?;
    let indices = a.shard.map_or_else(|| (0..games).collect(), |s| s.indices(games));
    let file = a.out.as_deref().map(EpisodeWriter::create).transpose()?;
    let bar = indicatif::ProgressBar::new(indices.len() as u64);
    let on_done = |line: &GameLine| {
        if let Some(f) = &file {
            f.write_json(line);
        }
        bar.inc(1);
    };
    let (base, jobs, max) = (
        a.base.seed_base,
        a.jobs as usize,
        a.max_throws.unwrap_or(30) as usize,
    );
    let lines = game_sweep::run(&setup(a), base, &indices, jobs, max, &reracks, &on_done)?;
    bar.finish_and_clear();
    if let Some(f) = file {
        f.finish()?;
    }
    let summary = GameSummary::of(&lines);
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
    let first = std::fs::read_to_string(&a.files[0]).unwrap_or_default();
    if first
        .lines()
        .find(|l| !l.trim().is_empty())
        .is_some_and(game_sweep::is_game_line)
    {
        let mut lines = Vec::new();
        for f in &a.files {
            lines.extend(game_sweep::read_game_lines(f)?);
        }
        let summary = GameSummary::of(&lines);
        return a.output.print(&summary, || summary.to_text());
    }
    let mut lines = Vec::new();
    for f in &a.files {
        lines.extend(sweep::read_episode_lines(f)?);
    }
    let summary = Summary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}
