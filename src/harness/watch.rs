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
            let row = self.row(ball)?;
            self.flight.push(row);
        }
        if let Some(r) = &mut self.recorder {
            r.capture(self.world.truth())?;
        }
        Ok(())
    }

    /// The released ball's state after the step, read from its free joint:
    /// `qpos` and `qvel` are already the step's end, where the derived
    /// `xpos` would need a whole `mj_forward` a step (3 % of an episode).
    fn row(&self, ball: usize) -> Result<TrajectoryRow> {
        let scene = self.world.truth();
        let b = scene.ids.balls[ball];
        let model = scene.sim.model();
        let (pa, da) = (model.joint_qpos_adr(b.joint), model.joint_dof_adr(b.joint));
        let (p, v) = (&scene.sim.qpos()[pa..pa + 7], &scene.sim.qvel()[da..da + 6]);
        let quat =
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[3], p[4], p[5], p[6]));
        // A free joint's angular velocity is in the body's own frame.
        let omega = quat * nalgebra::Vector3::new(v[3], v[4], v[5]);
        Ok(TrajectoryRow {
            t: scene.sim.time(),
            pos: [p[0], p[1], p[2]],
            vel: [v[0], v[1], v[2]],
            omega: omega.into(),
        })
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
