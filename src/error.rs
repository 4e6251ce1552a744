//! The crate's one error type.
//!
//! Every case that a caller or a test tells apart has its own variant with
//! the numbers it concerns, so that code matches on fields, never on text.

use std::path::PathBuf;

/// Which limit of a joint a motion or command would break.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    /// Speed, rad/s.
    Speed,
    /// Acceleration, rad/s².
    Acceleration,
}

impl std::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitKind::Speed => "move at",
            LimitKind::Acceleration => "accelerate at",
        })
    }
}

/// Why a gripper target has no top-down inverse-kinematics solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unreachable {
    /// A coordinate is NaN or infinite.
    NotFinite,
    /// The target lies within the wrist offset of the base axis.
    InsideWristOffset { distance: f64, offset: f64 },
    /// The wrist would be `by` metres beyond the arm's reach `reach`.
    TooFar { by: f64, reach: f64 },
    /// The wrist would be `by` metres too close to the shoulder.
    TooClose { by: f64 },
    /// The numerical IK found no solution within the joint limits.
    NoSolution { closest_error: f64 },
}

impl std::fmt::Display for Unreachable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unreachable::NotFinite => write!(f, "is not finite"),
            Unreachable::InsideWristOffset { distance, offset } => write!(
                f,
                "is {distance:.3} m from the base axis, inside the wrist offset {offset} m: out of reach by {:.3} m",
                offset - distance
            ),
            Unreachable::TooFar { by, reach } => {
                write!(f, "is out of reach by {by:.4} m (the arm reaches {reach:.3} m)")
            }
            Unreachable::TooClose { by } => write!(f, "is too close to the shoulder by {by:.4} m"),
            Unreachable::NoSolution { closest_error } => write!(
                f,
                "has no joint solution within the limits (closest error {closest_error:.3e})"
            ),
        }
    }
}

/// Why a re-rack at a count of cups is not allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RerackProblem {
    /// The rules have no compact formation for that many cups.
    NoFormation,
    /// Not fewer than the rack's `cups`: it would re-rack a full rack.
    NotFewer { cups: usize },
    /// The count is named twice.
    Repeated,
}

impl std::fmt::Display for RerackProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RerackProblem::NoFormation => {
                let counts = crate::layout::FORMATION_COUNTS.map(|c| c.to_string());
                write!(f, "the rules have formations for {} cups", counts.join(", "))
            }
            RerackProblem::NotFewer { cups } => write!(f, "the rack has {cups} cups; a re-rack needs fewer"),
            RerackProblem::Repeated => write!(f, "the count is given twice"),
        }
    }
}

/// Everything that can go wrong in beerpong, from loading a model to a throw.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The MuJoCo shared library is not the version the headers describe.
    #[error("MuJoCo library version {library} does not match the headers' version {header}")]
    VersionMismatch { library: i32, header: i32 },

    /// MuJoCo could not load or compile a model file.
    #[error("cannot load model {}: {message}", path.display())]
    Load { path: PathBuf, message: String },

    /// A scene file that another includes is not well-formed XML (MuJoCo's
    /// message names only the including line).
    #[error("cannot load model {}: {} is broken: {message}", root.display(), file.display())]
    BrokenInclude {
        root: PathBuf,
        file: PathBuf,
        message: String,
    },

    /// MuJoCo raised a fatal error (`mju_error`) inside a call; the call was
    /// abandoned and the simulation state must be reset before further use.
    #[error("MuJoCo error in {call}: {message}")]
    Mujoco { call: &'static str, message: String },

    /// A named element does not exist in the model.
    #[error("no {kind} named `{name}` in the model")]
    UnknownName { kind: &'static str, name: String },

    /// An element index beyond the elements of its kind.
    #[error("{kind} index {index} out of range: the model has {count}")]
    IndexOutOfRange {
        kind: &'static str,
        index: usize,
        count: usize,
    },

    /// Two simulations (or a simulation and a renderer) belong to models of
    /// different sizes.
    #[error("{what}: the models have different sizes")]
    LayoutMismatch { what: &'static str },

    /// An equality constraint is not of the kind an operation needs.
    #[error("equality `{name}` is a {found}, not a {expected}")]
    WrongEqualityKind {
        name: String,
        expected: &'static str,
        found: &'static str,
    },

    /// The model lacks something the robot needs (an actuator property, a
    /// custom number of the right length, ...).
    #[error("the model does not fit the robot: {what}")]
    ModelMismatch { what: String },

    /// A simulation option outside what MuJoCo can integrate.
    #[error("option {name} = {value} is invalid: need {expected}")]
    InvalidOption {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },

    /// The simulation diverged (MuJoCo's bad-qpos/qvel/qacc checks fired).
    #[error("simulation unstable at t = {time:.4} s: {warning} (index {info})")]
    Instability {
        time: f64,
        warning: &'static str,
        info: i32,
    },

    /// A step needed more contacts or constraint rows than the model's
    /// `<size nconmax njmax>` leave room for; MuJoCo would have dropped some.
    #[error(
        "the model's size is exceeded at t = {time:.4} s: {warning} (room for {limit}; raise nconmax or njmax in <size>)"
    )]
    SizeExceeded {
        time: f64,
        warning: &'static str,
        /// The size that ran out, as MuJoCo reports it (`nconmax` or `njmax`).
        limit: i32,
    },

    /// The simulation was left in an undefined state by an earlier error.
    #[error("simulation state is invalid after an earlier MuJoCo error; call reset() first")]
    Poisoned,

    /// No OpenGL context could be made (no EGL, no OSMesa, bad `MUJOCO_GL`).
    #[error("no OpenGL: {reason}")]
    NoOpenGl { reason: String },

    /// A body without a camera was asked for an image.
    #[error("{what} has no camera")]
    NoCamera { what: &'static str },

    /// The episode ran past its time limit (a brain that never ends).
    #[error("the episode ran past its limit of {limit_s} s of simulated time")]
    TimeLimit { limit_s: f64 },

    /// A requested image is empty or larger than is ever rendered.
    #[error("image size {width}x{height} outside 1x1..{max_width}x{max_height}")]
    ImageSize {
        width: u32,
        height: u32,
        max_width: u32,
        max_height: u32,
    },

    /// A window that does not lie in the image it is a window of.
    #[error("window {}x{} at ({}, {}) is not inside the {}x{} image", window[2], window[3], window[0], window[1], full[0], full[1])]
    ImageWindow { window: [u32; 4], full: [u32; 2] },

    /// A camera ray that never meets the plane the object is on.
    #[error("ray through pixel ({:.1}, {:.1}) misses the plane z = {plane_z}", pixel[0], pixel[1])]
    RayMissesPlane { pixel: [f64; 2], plane_z: f64 },

    /// The overhead image shows no ball to pick.
    #[error("no ball found in the overhead image")]
    NoBallDetected,

    /// Balls were seen, but none where the hand can take it from above
    /// (e.g. one lying at the far end of the table).
    #[error("no ball in reach: {seen} seen, the nearest {nearest_m:.3} m from the base")]
    NoBallInReach { seen: usize, nearest_m: f64 },

    /// The hand closed but holds no ball.
    #[error("the hand closed on nothing: no ball at the grip point")]
    GraspFailed,

    /// The camera calibration saw the held ball in too few poses.
    #[error("camera calibration: the held ball was seen in {seen} poses, {needed} are needed")]
    CalibrationFailed { seen: usize, needed: usize },

    /// A target for the gripper that the arm cannot reach.
    #[error("target ({:.3}, {:.3}, {:.3}) {reason}", target[0], target[1], target[2])]
    Unreachable { target: [f64; 3], reason: Unreachable },

    /// A joint motion or command that would break a speed or acceleration
    /// limit (joints are numbered 1..=6 as on the UR3).
    #[error("joint {joint} would {kind} {value:.3}, above its limit {limit:.3}")]
    Limit {
        joint: usize,
        kind: LimitKind,
        value: f64,
        limit: f64,
    },

    /// A joint position outside its range (joints 1..=6).
    #[error("joint {joint} position {value:.3} rad outside its range [{lo:.3}, {hi:.3}]")]
    JointRange {
        joint: usize,
        value: f64,
        lo: f64,
        hi: f64,
    },

    /// A cup index beyond the rack.
    #[error("cup {cup} does not exist: cups are 0..{}", count.saturating_sub(1))]
    UnknownCup { cup: usize, count: usize },

    /// A called shot that names no cup: the words not understood, and the
    /// rack's names (empty: a rack named by number only) and count.
    #[error(
        "cannot tell which cup \"{text}\" calls{}; the cups are {}numbers 0..{}",
        if unknown.is_empty() { String::new() } else { format!(" (words not understood: {})", unknown.join(", ")) },
        if names.is_empty() { String::new() } else { format!("named {} or ", names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")) },
        count.saturating_sub(1)
    )]
    CallNotUnderstood {
        text: String,
        unknown: Vec<String>,
        names: Vec<String>,
        count: usize,
    },

    /// A called shot that names more than one cup.
    #[error("\"{text}\" calls more than one cup: {cups:?}")]
    CallAmbiguous { text: String, cups: Vec<usize> },

    /// A called cup that is no longer on the table.
    #[error("the called cup {cup}{} is already gone", name.as_ref().map_or(String::new(), |n| format!(" (\"{n}\")")))]
    CupGone { cup: usize, name: Option<String> },

    /// The speech model is not where it should be.
    #[error("speech model not found at {}: install the Debian package `pocketsphinx-en-us`", path.display())]
    SpeechModelMissing { path: PathBuf },

    /// A PocketSphinx call failed.
    #[error("speech recognition failed at {step} (code {code})")]
    SpeechDecoder { step: &'static str, code: i32 },

    /// A WAV file that cannot be read.
    #[error("cannot read {} as a WAV file: {reason}", path.display())]
    BadWav { path: PathBuf, reason: String },

    /// A recording in which no call was heard.
    #[error("nothing heard in {}: no call recognised, nothing thrown", path.display())]
    NothingHeard { path: PathBuf },

    /// A recording heard, but with too little confidence to name a cup.
    #[error(
        "\"{text}\" heard in {} with confidence {confidence:.2}, under the {least:.2} a call needs; not understood, nothing thrown",
        path.display()
    )]
    HeardUnsure {
        path: PathBuf,
        text: String,
        confidence: f64,
        least: f64,
    },

    /// A recording heard, that names no cup.
    #[error("\"{text}\" heard in {} names no cup of the rack; nothing thrown", path.display())]
    HeardNoCup { path: PathBuf, text: String },

    /// A cup the throw cannot reach within the joint speed limits: it needs
    /// `needed` m/s at release where the limits give at most `available`.
    #[error(
        "cup {cup} is out of reach: needs {needed:.2} m/s at release, at most {available:.2} m/s within {:.0} % of the speed limits{}",
        100.0 * speed_fraction,
        short.map_or(String::new(), |s| format!(" (the fastest swing lands {s:.3} m short)"))
    )]
    OutOfReach {
        cup: usize,
        needed: f64,
        available: f64,
        speed_fraction: f64,
        /// How far short the fastest allowed swing lands, where known.
        short: Option<f64>,
    },

    /// A re-rack the rules do not allow (`--rerack`).
    #[error("cannot re-rack at {count} cups left: {reason}")]
    Rerack { count: usize, reason: RerackProblem },

    /// The throw planner found no swing that brings the ball down to the rim.
    #[error("no throw at cup {cup} comes down to the rim")]
    NoThrow { cup: usize },

    /// A configuration value outside what the operation accepts.
    #[error("{name} = {value} is invalid: need {expected}")]
    InvalidArgument {
        name: &'static str,
        value: String,
        expected: &'static str,
    },

    /// The balls could not be placed apart within the placement region.
    #[error("cannot place the balls apart in the region after {tries} tries")]
    PlacementFailed { tries: usize },

    /// A line of an input file that does not parse.
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },

    /// Input files with nothing in them to report on (no game or episode
    /// line in any).
    #[error("no game or episode lines in {}", paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    EmptyInput { paths: Vec<PathBuf> },

    /// An output file that could not be written, or an external program
    /// (ffmpeg) that failed on it.
    #[error("cannot write {}: {reason}", path.display())]
    Output { path: PathBuf, reason: String },

    /// Drawing text onto a video frame failed.
    #[error("cannot draw the caption on a video frame: {reason}")]
    Caption { reason: String },

    /// `--shard auto` outside a Slurm array task or a Kubernetes Indexed Job.
    #[error(
        "--shard auto: no Slurm array task or Kubernetes Indexed Job here: none of {} is set",
        looked_for.join(", ")
    )]
    NoShardEnv { looked_for: Vec<&'static str> },

    /// A scheduler's variable that `--shard auto` needs, missing or not
    /// making a shard.
    #[error(
        "--shard auto: {variable} {}: need {expected}",
        value.as_ref().map_or("is not set".to_owned(), |v| format!("= {v}"))
    )]
    ShardEnv {
        variable: &'static str,
        value: Option<String>,
        expected: String,
    },

    /// `--shards N` and the scheduler's count of tasks disagree.
    #[error(
        "--shards {given}, but the scheduler counts {scheduler} tasks (the Slurm array's size, or BEERPONG_SHARDS)"
    )]
    ShardCount { given: usize, scheduler: usize },

    /// `--resume` on a file whose line `index` is not of this sweep (another
    /// seed base, or another shard's episode).
    #[error("cannot resume {}: line {line} (index {index}) {reason}", path.display())]
    ResumeMismatch {
        path: PathBuf,
        line: usize,
        index: usize,
        reason: String,
    },

    /// Merged lines of a sweep with indices missing or given more than once.
    /// (`missing` and `duplicated` list the first of their counts.)
    #[error("the sweep from seed base {seed_base} is incomplete: {}", incomplete_text(*expected, (*missing_count, missing), (*duplicated_count, duplicated)))]
    IncompleteSweep {
        seed_base: u64,
        expected: usize,
        missing_count: usize,
        missing: Vec<usize>,
        duplicated_count: usize,
        duplicated: Vec<usize>,
    },

    /// An I/O error with the path it concerns.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// An export would replace a file that differs from what it writes
    /// (an edited scene file, say).
    #[error("{} exists and differs from the built-in file; --force replaces it", path.display())]
    WouldOverwrite { path: PathBuf },

    /// A worker thread of a sweep panicked.
    #[error("a sweep worker panicked")]
    WorkerPanicked,
}

/// What [`Error::IncompleteSweep`] says: the first indices of each kind.
fn incomplete_text(expected: usize, missing: (usize, &[usize]), duplicated: (usize, &[usize])) -> String {
    let list = |(count, v): (usize, &[usize])| {
        let head: Vec<String> = v.iter().take(10).map(|k| k.to_string()).collect();
        let more = count.saturating_sub(head.len());
        head.join(", ")
            + &if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
    };
    let mut parts = Vec::new();
    if missing.0 > 0 {
        parts.push(format!("{} of {expected} missing ({})", missing.0, list(missing)));
    }
    if duplicated.0 > 0 {
        parts.push(format!(
            "{} given more than once ({})",
            duplicated.0,
            list(duplicated)
        ));
    }
    format!("indices {}", parts.join("; "))
}

/// Shorthand used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// `Ok(())` where `ok`, else [`Error::InvalidArgument`] naming the argument,
/// its `value` and what was `expected` (checks of a library call's numbers).
pub fn ensure_argument(ok: bool, name: &'static str, value: f64, expected: &'static str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name,
            value: value.to_string(),
            expected,
        })
    }
}
