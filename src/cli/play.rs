//! `play`: one full episode.

use super::args::{BallArg, JsonArg, LayoutArg, SeedArg, VideoArg, WorldArg, check_outputs};
use super::call::CallArg;
use crate::brain::{self, throw::Planner};
use crate::harness::play;
use crate::harness::plot;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct PlayArgs {
    #[command(flatten)]
    seed: SeedArg,
    /// The target (default: seed mod the rack's count).
    #[command(flatten)]
    call: CallArg,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    world: WorldArg,
    #[arg(long, value_enum, default_value_t = Planner::Model)]
    planner: Planner,
    #[command(flatten)]
    video: VideoArg,
    /// Also write each video frame as PNG into this directory.
    #[arg(long)]
    frames: Option<PathBuf>,
    /// PNG with side and top views of the planned and actual ball path.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// CSV of the ball's state (ground truth) from release to rest:
    /// t,x,y,z,vx,vy,vz, then wx,wy,wz (spin).
    #[arg(long)]
    trajectory: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn play(a: PlayArgs) -> anyhow::Result<()> {
    let files = [
        a.video.video.as_deref(),
        a.plot.as_deref(),
        a.trajectory.as_deref(),
    ];
    let layout = a.layout.get();
    let seed = a.seed.seed;
    let target = match a.call.cup(layout)? {
        Some(cup) => cup,
        None => play::default_target(seed, layout.cup_count()),
    };
    check_outputs(&files, &[a.frames.as_deref()])?;
    let mut world = a.ball.world_on(layout, &a.world.world)?;
    let mut brain = brain::player(a.ball.ball, layout, a.planner)?;
    let recorder = a.video.recorder(world.truth(), a.frames.as_deref())?;
    let r = play::play(&mut world, brain.as_mut(), a.planner, seed, target, recorder)?;
    if let Some(path) = &a.trajectory {
        play::write_trajectory_csv(path, &r.trajectory)?;
    }
    if let Some(path) = &a.plot {
        plot::episode_plot(path, world.truth(), &r)?;
    }
    a.output.print(&r, || r.to_text())
}
