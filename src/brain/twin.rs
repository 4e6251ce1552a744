//! The robot's imagined copy of the world: its own model file
//! ([`knowledge::load_model`]), set to what it senses and believes, run as a
//! [`Body`] so that the same executive code drives it as drives the real one.
//! Loaded once per brain and reset for every rollout.

use crate::brain::ballistics::BallState;
use crate::brain::knowledge;
use crate::error::{Error, Result};
use crate::io::{Body, Command, Observation, Window};
use crate::plant::{BallKind, Scene};
use image::RgbImage;
use nalgebra::{Point3, Vector3};
use std::collections::VecDeque;

/// The brain's own simulation.
pub struct Twin {
    scene: Scene,
    /// The command latency as the brain measured it: commands wait here
    /// this many ticks before they act.
    delay: VecDeque<Command>,
    /// The imagined ball after each tick since the reset.
    trace: Vec<Tick>,
}

/// The imagined ball at one tick.
#[derive(Debug, Clone, Copy)]
struct Tick {
    time: f64,
    pos: Vector3<f64>,
    spin: Vector3<f64>,
    held: bool,
}

/// A ball whose acceleration departs from the flight model's (gravity and
/// the air's) by more than this (m/s²) is being pushed. Against gravity
/// alone a ping-pong ball's drag (3 m/s² at 5 m/s) read as a push to the
/// end of its flight.
const FREE_FLIGHT_ACCEL_TOLERANCE: f64 = 2.0;

/// The imagined ball's flight once the hand has let it go.
#[derive(Debug, Clone, PartialEq)]
pub struct ImaginedFlight {
    /// From the release instant the swing was timed for to the tick at
    /// which the hand had let go (s): the fingers' latency and the servos'
    /// lag, over which the hand still carries the ball along its arc.
    pub let_go_after: f64,
    /// The ball's centre from then on, a point a tick.
    pub path: Vec<Vector3<f64>>,
    /// Its spin then (rad/s, world frame), which the camera cannot see.
    pub spin: Vector3<f64>,
}

/// The step of an imagined flight's path (s): the brain's own model's.
pub const PATH_STEP: f64 = 1e-3;

impl ImaginedFlight {
    /// The ball's state as the flight starts (`None` for a path too short
    /// to tell its velocity).
    pub fn start_state(&self) -> Option<BallState> {
        match self.path.as_slice() {
            [p0, p1, p2, ..] => Some(BallState {
                pos: *p0,
                // Second order, one-sided: the chord's velocity is that of
                // half a tick later (g dt / 2 off, 3 mm over a flight).
                vel: (4.0 * p1 - 3.0 * p0 - p2) / (2.0 * PATH_STEP),
                omega: self.spin,
            }),
            _ => None,
        }
    }
}

impl std::fmt::Debug for Twin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Twin")
            .field("ball", &self.scene.ball_kind)
            .finish()
    }
}

/// Where the twin puts a ball it does not imagine (none seen, or none
/// that the arm could reach): 100 m above the base, falling for 4.5 s
/// before it meets anything, so it adds no contact to the imagined solver
/// (a ball resting anywhere adds six constraint rows to each step's).
pub const OUT_OF_REACH: Vector3<f64> = Vector3::new(0.0, 0.0, 100.0);

/// Where the imagined world starts a rollout.
#[derive(Debug, Clone, PartialEq)]
pub struct TwinStart {
    /// The encoders' readings.
    pub observation: Observation,
    /// The held ball's centre in the ee frame, as believed.
    pub ball_in_ee: Vector3<f64>,
    /// The other ball on the table, if one was seen (and the imagined arm
    /// could touch it); else it is put [`OUT_OF_REACH`].
    pub other_ball: Option<Vector3<f64>>,
    /// The command last sent (the actuators' state).
    pub last_command: Command,
    /// The command latency (control ticks) and the commands still on their
    /// way (oldest first; the last `latency_ticks` sent).
    pub latency_ticks: usize,
    pub in_flight: Vec<Command>,
}

/// The imagined world at one instant, to go on from more than once (the
/// let-go probes share their swing's wind-up).
pub struct TwinSnapshot {
    scene: Scene,
    delay: VecDeque<Command>,
    trace: Vec<Tick>,
}

impl std::fmt::Debug for TwinSnapshot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TwinSnapshot")
            .field("time", &self.scene.sim.time())
            .finish()
    }
}

impl Twin {
    /// Loads the brain's own model for `ball`.
    pub fn load(ball: BallKind) -> Result<Twin> {
        Twin::for_table(ball, crate::layout::Table::Seed)
    }

    /// The twin on `table`.
    pub fn for_table(ball: BallKind, table: crate::layout::Table) -> Result<Twin> {
        Ok(Twin {
            scene: knowledge::load_model(ball, table)?,
            delay: VecDeque::new(),
            trace: Vec::new(),
        })
    }

    /// The model the twin runs (the brain's own).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Resets the imagined world to `start`: arm and fingers as sensed, the
    /// held ball welded where it is believed, the actuators as last commanded.
    pub fn reset(&mut self, start: &TwinStart) -> Result<()> {
        let twin = &mut self.scene;
        twin.reset()?;
        let s = &start.observation;
        let m = twin.sim.model();
        let ids = twin.ids.clone();
        let arm: Vec<(usize, usize)> = ids
            .arm_joints
            .iter()
            .map(|&j| (m.joint_qpos_adr(j), m.joint_dof_adr(j)))
            .collect();
        let fingers: Vec<(usize, usize)> = ids
            .finger_joints
            .iter()
            .map(|&j| (m.joint_qpos_adr(j), m.joint_dof_adr(j)))
            .collect();
        for (i, &(qa, da)) in arm.iter().enumerate() {
            twin.sim.qpos_mut()[qa] = s.q[i];
            twin.sim.qvel_mut()[da] = s.qd[i];
        }
        for (i, &(qa, da)) in fingers.iter().enumerate() {
            twin.sim.qpos_mut()[qa] = s.fingers[i];
            twin.sim.qvel_mut()[da] = 0.0;
        }
        let ee = crate::brain::kinematics::forward(&s.q);
        let held = (ee * Point3::from(start.ball_in_ee)).coords;
        twin.place_ball(0, held)?;
        twin.place_ball(1, start.other_ball.unwrap_or(OUT_OF_REACH))?;
        twin.attach_ball(0)?;
        // What acts now is what was sent a latency ago.
        let n = start.latency_ticks;
        let mut queue: VecDeque<Command> = start.in_flight.iter().copied().collect();
        while queue.len() < n + 1 {
            queue.push_front(start.last_command);
        }
        while queue.len() > n + 1 {
            queue.pop_front();
        }
        let acting = queue.pop_front().unwrap_or(start.last_command);
        twin.actuate(&acting)?;
        self.delay = queue;
        self.trace.clear();
        twin.sim.forward()
    }

    /// The imagined world as it is now.
    pub fn snapshot(&self) -> Result<TwinSnapshot> {
        Ok(TwinSnapshot {
            scene: self.scene.try_clone()?,
            delay: self.delay.clone(),
            trace: self.trace.clone(),
        })
    }

    /// Overwrites `snapshot` with the imagined world as it is now, reusing
    /// its allocation.
    pub fn snapshot_into(&self, snapshot: &mut TwinSnapshot) -> Result<()> {
        snapshot.scene.copy_from(&self.scene)?;
        snapshot.delay.clone_from(&self.delay);
        snapshot.trace.clone_from(&self.trace);
        Ok(())
    }

    /// Puts the imagined world back as it was at `snapshot`: it steps on
    /// from there bit for bit as it did then. The let-go it expects
    /// ([`Self::expect_let_go_late`]) comes back too.
    pub fn restore(&mut self, snapshot: &TwinSnapshot) -> Result<()> {
        self.scene.copy_from(&snapshot.scene)?;
        self.delay.clone_from(&snapshot.delay);
        self.trace.clone_from(&snapshot.trace);
        Ok(())
    }

    /// The imagined ball's flight after time `t` (the robot's clock), from
    /// the first tick it flies free: the hand no longer holds it and
    /// nothing pushes it any more (the opening fingers can, for a few
    /// milliseconds after the weld lets go). `None` if it never let go.
    pub fn flight_since(&self, t: f64) -> Option<ImaginedFlight> {
        let later: Vec<&Tick> = self.trace.iter().filter(|k| k.time >= t - 1e-9).collect();
        let let_go = later.iter().position(|k| !k.held)?;
        let (dt, air) = (self.period(), self.scene.flight_model());
        // The last tick at which the ball accelerates otherwise than in
        // free flight: a push.
        let pushed = (let_go.max(1)..later.len().saturating_sub(1)).rev().find(|&k| {
            let (before, now, after) = (later[k - 1], later[k], later[k + 1]);
            let a = (after.pos - 2.0 * now.pos + before.pos) / (dt * dt);
            let free = air.acceleration(&BallState {
                pos: now.pos,
                vel: (after.pos - before.pos) / (2.0 * dt),
                omega: now.spin,
            });
            (a - free).norm() > FREE_FLIGHT_ACCEL_TOLERANCE
        });
        let start = pushed.map_or(let_go, |k| k + 1);
        let first = later.get(start)?;
        Some(ImaginedFlight {
            let_go_after: first.time - t,
            path: later[start..].iter().map(|k| k.pos).collect(),
            spin: first.spin,
        })
    }

    /// The hand's let-go as the brain believes it: `late` s after its
    /// model's nominal latency (learned, [`crate::brain::let_go`]).
    pub fn expect_let_go_late(&mut self, late: f64) {
        self.scene.gripper.release_jitter = late;
    }

    /// Control ticks from the fingers' open command reaching the imagined
    /// hand to its letting go, with the hand `late` s after its nominal
    /// latency.
    pub fn let_go_ticks(&self, late: f64) -> usize {
        let mut gripper = self.scene.gripper.clone();
        gripper.release_jitter = late;
        gripper.release_ticks(self.period())
    }

    /// The imagined held ball's centre.
    pub fn ball_position(&self) -> Vector3<f64> {
        self.scene.true_ball_position(0)
    }

    /// Runs until the imagined ball descends through `rim_z` (arm holding
    /// under `hold`); where it does, or None within `max_time`. Once the
    /// ball is let go and beyond the fingers' reach, nothing but the air
    /// acts on it, so the rest of its flight is the flight model's (which
    /// is the model's own RK4 flight to 1e-9 m, `tests/physics.rs`) and the
    /// arm is no longer stepped: a quarter of a rollout's steps saved.
    pub fn fly_to(&mut self, rim_z: f64, max_time: f64, hold: &Command) -> Result<Option<Vector3<f64>>> {
        let mut prev = self.ball_position();
        let steps = (max_time / self.period()) as usize;
        for k in 0..steps {
            if self.ball_clear_of_hand() {
                return Ok(self.fly_free_to(rim_z, steps - k));
            }
            self.send(hold)?;
            self.scene.sim.forward()?;
            let p = self.ball_position();
            if prev.z >= rim_z && p.z < rim_z {
                return Ok(Some(crossing(prev, p, rim_z)));
            }
            prev = p;
        }
        Ok(None)
    }

    /// Whether the imagined ball is let go, out of the arm's and the hand's
    /// reach (no geom of theirs can touch it within the next step) and
    /// moving away from the hand: from then on the braking arm falls behind
    /// it.
    fn ball_clear_of_hand(&self) -> bool {
        let s = &self.scene;
        let hand = s.sim.body_position(s.ids.hand);
        let away = (self.ball_position() - hand).dot(&(s.ball_velocity(0) - s.sim.body_velocity(s.ids.hand)));
        s.held_ball().is_none() && away > 0.0 && s.ball_apart_from_arm(0) == Some(true)
    }

    /// The free flight from the imagined ball's state now, by the flight
    /// model, for at most `steps` ticks, traced as the steps would be.
    fn fly_free_to(&mut self, rim_z: f64, steps: usize) -> Option<Vector3<f64>> {
        let (model, dt) = (self.scene.flight_model(), self.period());
        let mut s = BallState {
            pos: self.ball_position(),
            vel: self.scene.ball_velocity(0),
            omega: self.scene.ball_spin(0),
        };
        let mut time = self.scene.sim.time();
        for _ in 0..steps {
            let next = model.step(&s, dt);
            time += dt;
            self.trace.push(Tick {
                time,
                pos: next.pos,
                spin: next.omega,
                held: false,
            });
            if s.pos.z >= rim_z && next.pos.z < rim_z {
                return Some(crossing(s.pos, next.pos, rim_z));
            }
            s = next;
        }
        None
    }
}

/// The twin as a body whose every step also notes (in `clear`) whether the
/// imagined ball has flown out of the hand's reach: from then on only its
/// flight matters, which the flight model goes on with
/// ([`Twin::fly_to`]), and the rest of the arm's braking need not be
/// imagined.
pub struct Watching<'t> {
    twin: &'t mut Twin,
    clear: &'t std::cell::Cell<bool>,
}

impl Twin {
    /// This twin, its steps noting in `clear` when the ball is out of reach.
    pub fn watching<'t>(&'t mut self, clear: &'t std::cell::Cell<bool>) -> Watching<'t> {
        Watching { twin: self, clear }
    }
}

impl Body for Watching<'_> {
    fn period(&self) -> f64 {
        self.twin.period()
    }

    fn observe(&self) -> Observation {
        self.twin.observe()
    }

    fn send(&mut self, command: &Command) -> Result<()> {
        self.twin.send(command)?;
        self.clear.set(self.twin.ball_clear_of_hand());
        Ok(())
    }

    fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<RgbImage> {
        self.twin.capture_window(width, height, window)
    }
}

/// Where the segment `a`–`b` comes down through height `z`.
fn crossing(a: Vector3<f64>, b: Vector3<f64>, z: f64) -> Vector3<f64> {
    a + (b - a) * ((a.z - z) / (a.z - b.z))
}

impl Body for Twin {
    fn period(&self) -> f64 {
        self.scene.sim.model().timestep()
    }

    fn observe(&self) -> Observation {
        self.scene.observation()
    }

    fn send(&mut self, command: &Command) -> Result<()> {
        self.delay.push_back(*command);
        let acting = self.delay.pop_front().unwrap_or(*command);
        self.scene.step_under(&acting)?;
        self.trace.push(Tick {
            time: self.scene.sim.time(),
            pos: self.ball_position(),
            spin: self.scene.ball_spin(0),
            held: self.scene.held_ball().is_some(),
        });
        Ok(())
    }

    fn capture_window(&mut self, _width: u32, _height: u32, _window: Window) -> Result<RgbImage> {
        Err(Error::NoCamera {
            what: "the brain's imagined world",
        })
    }
}
