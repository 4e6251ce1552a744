//! What crosses the boundary between the world and the brain: the readings
//! a real UR3 with a Jaco hand gives its program, the set-points it takes,
//! and [`Body`], the one interface a brain drives.
//!
//! A brain holds a `&mut dyn Body` and nothing else of the world: it cannot
//! name the true simulation, only ask for what a robot's drivers deliver.

use crate::error::Result;
use image::RgbImage;

/// A camera's region of interest (the window of the image it reads out).
pub use crate::mujoco::Window;

/// Six arm joint values, base to wrist.
pub type Joints = [f64; 6];

/// What the robot senses of itself at one control tick (with the sensors'
/// noise; the brain never sees the exact values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The robot controller's clock (s).
    pub time: f64,
    /// Arm joint angles from the encoders (rad).
    pub q: Joints,
    /// Arm joint speeds (rad/s).
    pub qd: Joints,
    /// Finger angles from the Jaco's finger encoders (rad; open is negative).
    pub fingers: [f64; 3],
    /// Arm joint torques from the motor currents (N m).
    pub torque: Joints,
}

/// What the robot commands for the next control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Arm joint velocity set-points (rad/s); beyond a joint's speed limit
    /// they are an error, not clipped.
    pub arm_velocity: Joints,
    /// Finger angle set-points (rad), clamped to the fingers' range.
    pub fingers: [f64; 3],
}

impl Command {
    /// Arm still, fingers at `fingers`.
    pub fn hold(fingers: [f64; 3]) -> Command {
        Command {
            arm_velocity: [0.0; 6],
            fingers,
        }
    }
}

/// The robot as its program sees it: sensors in, set-points out, one
/// control period per [`Body::send`].
pub trait Body {
    /// The control period (s): each `send` lasts this long.
    fn period(&self) -> f64;
    /// The latest sensor readings.
    fn observe(&self) -> Observation;
    /// Applies a command for one control period and advances to the next tick.
    fn send(&mut self, command: &Command) -> Result<()>;
    /// An RGB image from the overhead camera.
    fn capture(&mut self, width: u32, height: u32) -> Result<RgbImage> {
        self.capture_window(width, height, Window::full(width, height))
    }
    /// The `window` of a `width` x `height` image from the overhead
    /// camera: only the region of interest is read out (and rendered), as
    /// an industrial camera does to keep up with a fast subject.
    fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<RgbImage>;
}
