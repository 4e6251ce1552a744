//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong in beerpong, from loading a model to a throw.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The MuJoCo shared library is not the version the headers describe.
    #[error("MuJoCo library version {library} does not match the headers' version {header}")]
    VersionMismatch { library: i32, header: i32 },

    /// MuJoCo could not load or compile a model file.
    #[error("cannot load model {}: {message}", path.display())]
    Load { path: PathBuf, message: String },

    /// MuJoCo raised a fatal error (`mju_error`) inside a call; the call was
    /// abandoned and the simulation state must be reset before further use.
    #[error("MuJoCo error in {call}: {message}")]
    Mujoco { call: &'static str, message: String },

    /// A named element does not exist in the model.
    #[error("no {kind} named `{name}` in the model")]
    UnknownName { kind: &'static str, name: String },

    /// The simulation diverged (MuJoCo's bad-qpos/qvel/qacc checks fired).
    #[error("simulation unstable at t = {time:.4} s: {warning} (index {info})")]
    Instability {
        time: f64,
        warning: &'static str,
        info: i32,
    },

    /// The simulation was left in an undefined state by an earlier error.
    #[error("simulation state is invalid after an earlier MuJoCo error; call reset() first")]
    Poisoned,

    /// An argument or model property is outside what the operation accepts.
    #[error("{0}")]
    Invalid(String),

    /// An I/O error with the path it concerns.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Shorthand used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
