//! beerpong: a UR3 arm with a Jaco hand playing beer pong in MuJoCo.
//!
//! The stages, one folder each, data flowing one way
//! (world → sensors → brain → actuators → world):
//! - [`mujoco`]: the FFI layer (with [`speech`]'s decoder and
//!   [`process`]'s C-runtime settings, the only places `unsafe` lives);
//! - [`plant`]: a beer-pong model as MuJoCo runs it (named elements, the
//!   hand's grip mechanics); the world's truth is one, the brain's own
//!   nominal copy another;
//! - [`world`]: the true simulation (private), its seeded uncertainty,
//!   physical events, ground truth and scoring;
//! - [`io`]: what crosses the boundary: observations, commands, the
//!   [`io::Body`] a brain drives;
//! - [`brain`]: perception, calibration, kinematics, control, planning;
//! - [`harness`]: episodes, sweeps, reports, video;
//! - [`speech`]: called shots by voice (PocketSphinx, offline);
//! - [`cli`]: one function per subcommand.

#![deny(unsafe_code)]

pub mod brain;
pub mod cli;
pub mod error;
pub mod harness;
pub mod io;
pub mod layout;
#[allow(unsafe_code)]
pub mod mujoco;
pub mod plant;
#[allow(unsafe_code)]
pub mod process;
pub mod speech;
pub mod world;

pub use error::{Error, Result};
