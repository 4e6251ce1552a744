//! The evaluation harness: episodes (world → observation → brain → command
//! → world), sweeps, reports, plots and video.

pub mod capture_test;
pub mod demo;
pub mod drop_test;
pub mod evaluation;
pub mod game;
pub mod game_sweep;
pub mod images;
pub mod info;
pub mod jsonl;
pub mod landing;
pub mod overlay;
pub mod pick;
pub mod play;
pub mod plot;
pub mod report;
pub mod resume;
pub mod sensitivity;
pub mod shard;
pub mod sweep;
pub mod tracking;
pub mod video;
pub mod watch;

use crate::brain::calibration::{Calibration, CalibrationConfig, calibrate};
use crate::brain::knowledge::Knowledge;
use crate::brain::runner::Runner;
use crate::error::Result;
use crate::world::World;

/// Sets up the world for `seed` and runs the brain's camera calibration
/// alone (arm from home, hand empty).
pub fn run_calibration(world: &mut World, seed: u64, cfg: &CalibrationConfig) -> Result<Calibration> {
    world.set_up(seed)?;
    // The robot is told which table and rack it stands at.
    let knowledge = Knowledge::for_layout(world.ball_kind(), world.truth().layout)?;
    let mut runner = Runner::new(world, knowledge.limits);
    runner.wait(0.1)?;
    calibrate(&mut runner, &knowledge, cfg, &Default::default())
}
