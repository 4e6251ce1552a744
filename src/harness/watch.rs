//! The world as the harness runs it during an episode: a [`Body`] that
//! passes everything through to the [`World`] and watches each step — the
//! ball's flight from the moment the hand lets it go (ground truth), and the
//! video frames. The brain sees only the `Body`.

use crate::error::Result;
use crate::harness::play::TrajectoryRow;
use crate::harness::video::Recorder;
use crate::io::{Body, Command, Observation, Window};
use crate::world::World;
use image::RgbImage;

/// A world with the harness's instruments on it.
pub struct Watched<'w> {
    world: &'w mut World,
    recorder: Option<Recorder>,
    /// The ball the hand held at the last step, if any.
    held: Option<usize>,
    ever_held: bool,
    /// The ball released, and its flight from the release step on.
    released: Option<usize>,
    flight: Vec<TrajectoryRow>,
    /// Where the grip point truly was when the hand took hold of a ball.
    grasp_grip: Option<nalgebra::Vector3<f64>>,
    /// The command last sent.
    last: Option<Command>,
}

impl<'w> Watched<'w> {
    pub fn new(world: &'w mut World, recorder: Option<Recorder>) -> Watched<'w> {
        let held = world.held_ball();
        Watched {
            world,
            recorder,
            held,
            ever_held: held.is_some(),
            released: None,
            flight: Vec::new(),
            grasp_grip: None,
            last: None,
        }
    }

    /// The world (ground truth, for the harness).
    pub fn world(&self) -> &World {
        self.world
    }

    /// The world to change or step outside the brain's view (the harness).
    pub fn world_mut(&mut self) -> &mut World {
        self.world
    }

    /// Where the grip point truly was when the hand took hold of a ball.
    pub fn grasp_grip(&self) -> Option<nalgebra::Vector3<f64>> {
        self.grasp_grip
    }

    /// The brain's last command with the arm stopped: what holds the robot
    /// still once the brain is done.
    pub fn hold_command(&self) -> Command {
        Command::hold(
            self.last
                .map_or(crate::plant::gripper::FINGERS_OPEN, |c| c.fingers),
        )
    }

    /// Whether the hand held a ball at any step so far.
    pub fn ever_held(&self) -> bool {
        self.ever_held
    }

    /// The ball the hand let go, once it has.
    pub fn released(&self) -> Option<usize> {
        self.released
    }

    /// The released ball's flight so far.
    pub fn flight(&self) -> &[TrajectoryRow] {
        &self.flight
    }

    /// The world, the flight and the recorder back.
    pub fn finish(self) -> (&'w mut World, Vec<TrajectoryRow>, Option<Recorder>) {
        (self.world, self.flight, self.recorder)
    }

    fn after_step(&mut self) -> Result<()> {
        let held = self.world.held_ball();
        self.ever_held |= held.is_some();
        if self.grasp_grip.is_none() && held.is_some() {
            let scene = self.world.truth_mut();
            scene.sim.forward()?;
            self.grasp_grip = Some(scene.sim.site_pose(scene.ids.grip).translation.vector);
        }
        if self.released.is_none()
            && let (Some(ball), None) = (self.held, held)
        {
            self.released = Some(ball);
        }
        self.held = held;
        if let Some(ball) = self.released {
            let row = self.row(ball);
            self.flight.push(row);
        }
        if let Some(r) = &mut self.recorder {
            r.capture(self.world.truth())?;
        }
        Ok(())
    }

    /// The released ball's state after the step, from its free joint
    /// ([`crate::plant::Scene::ball_joint_state`]: no `mj_forward` a step).
    fn row(&self, ball: usize) -> TrajectoryRow {
        let scene = self.world.truth();
        let [pos, vel, omega] = scene.ball_joint_state(ball);
        TrajectoryRow {
            t: scene.sim.time(),
            pos: pos.into(),
            vel: vel.into(),
            omega: omega.into(),
        }
    }
}

impl Body for Watched<'_> {
    fn period(&self) -> f64 {
        self.world.period()
    }

    fn observe(&self) -> Observation {
        self.world.observe()
    }

    fn send(&mut self, command: &Command) -> Result<()> {
        self.world.send(command)?;
        self.last = Some(*command);
        self.after_step()
    }

    fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<RgbImage> {
        self.world.capture_window(width, height, window)
    }
}
