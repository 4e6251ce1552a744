//! `game`: a whole game, until the rack is cleared or the throws are spent.

use super::args::{BallArg, JsonArg, LayoutArg, RerackArg, SeedArg, VideoArg, WorldArg, check_outputs};
use super::call::CallArg;
use crate::brain::{self, throw::Planner};
use crate::harness::game;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct GameArgs {
    #[command(flatten)]
    seed: SeedArg,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    world: WorldArg,
    #[arg(long, value_enum, default_value_t = Planner::Model)]
    planner: Planner,
    /// Most throws before the game ends with cups left.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..=200))]
    max_throws: u64,
    #[command(flatten)]
    rerack: RerackArg,
    /// The first throws' targets, called (then the robot chooses); a cup
    /// is named as the robot sees the rack at that throw, and one already
    /// gone is an error.
    #[command(flatten)]
    call: CallArg,
    #[command(flatten)]
    video: VideoArg,
    /// Also write each video frame as PNG into this directory. The game's
    /// video turns its camera to keep the ball in frame and captions each
    /// frame with the throw, the cups left and the last result.
    #[arg(long)]
    frames: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn game(a: GameArgs) -> anyhow::Result<()> {
    check_outputs(&[a.video.video.as_deref()], &[a.frames.as_deref()])?;
    let layout = a.layout.get();
    let reracks = a.rerack.get(layout)?;
    let calls = a.call.calls(layout)?;
    let mut world = a.ball.world_on(layout, &a.world.world)?;
    let mut brain = brain::player(a.ball.ball, layout, a.planner)?;
    let recorder = a.video.recorder(world.truth(), a.frames.as_deref())?;
    let recorder = recorder.map(|r| r.tracking(world.truth())).transpose()?;
    let rules = game::GameRules {
        max_throws: a.max_throws as usize,
        reracks: &reracks,
        calls: &calls,
    };
    let r = game::called_game(
        &mut world,
        brain.as_mut(),
        a.planner,
        a.seed.seed,
        rules,
        recorder,
    )?;
    a.output.print(&r, || r.to_text())
}
