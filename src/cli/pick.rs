//! `pick` and `pick-eval`: grasping a ball, once or over many seeds.

use super::args::{BallArg, JsonArg, PickSeeds, SeedArg, VideoArg, WorldArg, check_outputs, with_progress};
use crate::brain::pick::PickConfig;
use crate::brain::{self, throw::Planner};
use crate::harness::pick;
use crate::world::uncertainty::WorldSpec;
use clap::Args;

#[derive(Debug, Args)]
pub struct PickArgs {
    #[command(flatten)]
    seed: SeedArg,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    world: WorldArg,
    #[command(flatten)]
    video: VideoArg,
    #[command(flatten)]
    output: JsonArg,
}

pub fn pick(a: PickArgs) -> anyhow::Result<()> {
    check_outputs(&[a.video.video.as_deref()], &[])?;
    let mut world = a.ball.world(&a.world.world)?;
    let mut brain = brain::player(a.ball.ball, Default::default(), Planner::Model)?;
    let recorder = a.video.recorder(world.truth(), None)?;
    let cfg = PickConfig::default();
    let report = pick::run_pick(&mut world, brain.as_mut(), a.seed.seed, &cfg, recorder)?;
    a.output.print(&report, || report.to_text())
}

#[derive(Debug, Args)]
pub struct PickEvalArgs {
    #[command(flatten)]
    seeds: PickSeeds,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    output: JsonArg,
}

pub fn pick_eval(a: PickEvalArgs) -> anyhow::Result<()> {
    let mut world = a.ball.world(&WorldSpec::Nominal)?;
    let mut brain = brain::player(a.ball.ball, Default::default(), Planner::Model)?;
    let cfg = PickConfig::default();
    let summary = with_progress(a.seeds.seeds, |tick| {
        pick::pick_eval(&mut world, brain.as_mut(), a.seeds.range(), &cfg, tick)
    });
    a.output.print(&summary, || summary.to_text())
}
