//! The brain's executive: each control tick it reads the body's sensors,
//! computes the arm's velocity set-points with the joint controller and
//! sends them with the finger set-points (sensors → brain → actuators).

use crate::brain::control::{Blend, JointController, TrackingStats, Trajectory};
use crate::brain::kinematics::Joints;
use crate::brain::limits::Limits;
use crate::brain::timeline::{Phase, Timeline};
use crate::error::{LimitKind, Result};
use crate::io::{Body, Command, Observation, Window};

pub use crate::plant::gripper::{FINGERS_CLOSED, FINGERS_OPEN};

/// The executing robot: its body, its controller and what it recorded.
pub struct Runner<'a> {
    body: &'a mut dyn Body,
    /// The arm's limits, from the robot's own model.
    pub limits: Limits,
    pub controller: JointController,
    pub stats: TrackingStats,
    /// Current finger set-points.
    pub fingers: [f64; 3],
    /// Last commanded arm position (what the arm holds between moves).
    pub hold: Joints,
    /// The arm velocity set-points last sent (the robot's own record).
    last_velocity: Joints,
    /// The last commands sent, oldest first (what is still on its way
    /// through the command latency).
    recent: std::collections::VecDeque<Command>,
    /// The command latency (ticks) as measured; the position loop compares
    /// the encoders with the set-point of that many ticks ago.
    pub latency_ticks: usize,
    /// The last desired positions, oldest first.
    desired: std::collections::VecDeque<Joints>,
    /// The stages of its work so far.
    pub timeline: Timeline,
}

/// Everything a runner keeps but its body: what another body in the same
/// state (a twin restored from a snapshot) needs to go on identically.
#[derive(Debug, Clone)]
pub struct Memory {
    limits: Limits,
    controller: JointController,
    stats: TrackingStats,
    fingers: [f64; 3],
    hold: Joints,
    last_velocity: Joints,
    recent: std::collections::VecDeque<Command>,
    latency_ticks: usize,
    desired: std::collections::VecDeque<Joints>,
    timeline: Timeline,
}

/// How many past commands the runner keeps.
const RECENT: usize = 32;

impl<'a> Runner<'a> {
    /// Starts on `body` where its encoders say the arm is.
    pub fn new(body: &'a mut dyn Body, limits: Limits) -> Runner<'a> {
        let s = body.observe();
        Runner {
            body,
            limits,
            controller: JointController::default(),
            stats: TrackingStats::default(),
            fingers: s.fingers,
            hold: s.q,
            last_velocity: [0.0; 6],
            recent: std::collections::VecDeque::with_capacity(RECENT),
            latency_ticks: 0,
            desired: std::collections::VecDeque::with_capacity(RECENT),
            timeline: Timeline::default(),
        }
    }

    /// What it remembers, to [`Runner::resume`] from.
    pub fn memory(&self) -> Memory {
        let Runner {
            body: _,
            limits,
            controller,
            stats,
            fingers,
            hold,
            last_velocity,
            recent,
            latency_ticks,
            desired,
            timeline,
        } = self;
        Memory {
            limits: *limits,
            controller: controller.clone(),
            stats: *stats,
            fingers: *fingers,
            hold: *hold,
            last_velocity: *last_velocity,
            recent: recent.clone(),
            latency_ticks: *latency_ticks,
            desired: desired.clone(),
            timeline: timeline.clone(),
        }
    }

    /// Goes on with `body` as it went on when it remembered `memory`: the
    /// body must be in the state it was in then.
    pub fn resume(body: &'a mut dyn Body, memory: Memory) -> Runner<'a> {
        let Memory {
            limits,
            controller,
            stats,
            fingers,
            hold,
            last_velocity,
            recent,
            latency_ticks,
            desired,
            timeline,
        } = memory;
        Runner {
            body,
            limits,
            controller,
            stats,
            fingers,
            hold,
            last_velocity,
            recent,
            latency_ticks,
            desired,
            timeline,
        }
    }

    /// Starts a stage of its work (for the timeline).
    pub fn enter(&mut self, phase: Phase) {
        let t = self.sense().time;
        self.timeline.enter(phase, t);
    }

    /// The last `n` commands sent (at most 32), oldest first.
    pub fn recent_commands(&self, n: usize) -> Vec<Command> {
        let skip = self.recent.len().saturating_sub(n);
        self.recent.iter().skip(skip).copied().collect()
    }

    /// Sends a command as it is (no controller), for tests of the arm.
    pub fn send(&mut self, command: &Command) -> Result<()> {
        for (i, &vi) in command.arm_velocity.iter().enumerate() {
            // A relative 1e-9 for set-points computed at exactly the limit.
            self.limits.check(i, LimitKind::Speed, vi / (1.0 + 1e-9))?;
        }
        self.last_velocity = command.arm_velocity;
        self.fingers = command.fingers;
        self.body.send(command)?;
        if self.recent.len() == RECENT {
            self.recent.pop_front();
        }
        self.recent.push_back(*command);
        Ok(())
    }

    /// The set-points last sent: arm velocities and finger angles.
    pub fn last_command(&self) -> Command {
        Command {
            arm_velocity: self.last_velocity,
            fingers: self.fingers,
        }
    }

    /// Sensors, as the brain sees them.
    pub fn sense(&self) -> Observation {
        self.body.observe()
    }

    /// The control period (s).
    pub fn period(&self) -> f64 {
        self.body.period()
    }

    /// An overhead camera image.
    pub fn capture(&mut self, width: u32, height: u32) -> Result<image::RgbImage> {
        self.body.capture(width, height)
    }

    /// The `window` of an overhead camera image (its region of interest).
    pub fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<image::RgbImage> {
        self.body.capture_window(width, height, window)
    }

    /// One control tick towards the desired state. The feedback compares
    /// the encoders with the position desired a latency ago, where the arm
    /// can be by now: against the present set-point it would see the
    /// latency's lag q̇ L as an error, and the gain on that would speed the
    /// swing up by Kp L (10 % at 8 ms).
    pub fn tick(&mut self, q_des: &Joints, qd_des: &Joints) -> Result<()> {
        let s = self.sense();
        if self.desired.len() == RECENT {
            self.desired.pop_front();
        }
        self.desired.push_back(*q_des);
        let back = self.latency_ticks.min(self.desired.len() - 1);
        let q_ref = self.desired[self.desired.len() - 1 - back];
        let v = self
            .controller
            .command(&q_ref, qd_des, &s.q, self.period(), &self.limits);
        let command = Command {
            arm_velocity: v,
            fingers: self.fingers,
        };
        self.send(&command)?;
        let after = self.sense();
        let err = (0..6).map(|i| (q_des[i] - after.q[i]).abs()).fold(0.0, f64::max);
        self.stats.record(&after.qd, err, &after.torque, &self.limits);
        Ok(())
    }

    /// Executes a trajectory to its end.
    pub fn follow(&mut self, traj: &Trajectory) -> Result<()> {
        let steps = (traj.duration / self.period()).round() as usize;
        self.track(1..=steps, |t| traj.sample(t))?;
        self.hold = traj.goal;
        Ok(())
    }

    /// Ticks `ticks` of a motion whose desired state at time `t` (from its
    /// start) is `at(t)`.
    fn track(
        &mut self,
        ticks: std::ops::RangeInclusive<usize>,
        at: impl Fn(f64) -> (Joints, Joints, Joints),
    ) -> Result<()> {
        let dt = self.period();
        for k in ticks {
            let (q, qd, _) = at(k as f64 * dt);
            self.tick(&q, &qd)?;
        }
        Ok(())
    }

    /// Moves to `goal` through `via` as fast as `fractions` of the limits
    /// allow (the move to `via`, the move from it), turning towards the goal
    /// before it stops at `via` ([`Blend::fastest`]); enters `then` when the
    /// second move starts.
    pub fn move_through(
        &mut self,
        via: Joints,
        goal: Joints,
        fractions: (f64, f64),
        then: Phase,
    ) -> Result<Blend> {
        let blend = Blend::fastest(self.hold, via, goal, &self.limits, fractions, self.period())?;
        self.follow_blend(&blend, then)?;
        Ok(blend)
    }

    /// Follows `blend` (which must start where the arm is held); enters
    /// `then` when its second move starts.
    pub fn follow_blend(&mut self, blend: &Blend, then: Phase) -> Result<()> {
        let dt = self.period();
        let turn = (blend.second_starts / dt).round() as usize;
        log::debug!(
            "moves of {:.3} s and {:.3} s blended: the second starts {:.3} s before the first ends",
            blend.first.duration,
            blend.second.duration,
            blend.first.duration - blend.second_starts
        );
        log::trace!(
            "blend from {:.3?} through {:.3?} to {:.3?}",
            blend.first.start,
            blend.first.goal,
            blend.second.goal
        );
        let steps = (blend.duration() / dt).round() as usize;
        self.track(1..=turn, |t| blend.sample(t))?;
        self.enter(then);
        self.track(turn + 1..=steps, |t| blend.sample(t))?;
        self.hold = blend.second.goal;
        Ok(())
    }

    /// Holds the last commanded position for `seconds`.
    pub fn wait(&mut self, seconds: f64) -> Result<()> {
        let q = self.hold;
        for _ in 0..(seconds / self.period()).round() as usize {
            self.tick(&q, &[0.0; 6])?;
        }
        Ok(())
    }

    /// Moves to `goal` as fast as `fraction` of the limits allows.
    pub fn move_to(&mut self, goal: Joints, fraction: f64) -> Result<Trajectory> {
        let start = self.hold;
        let traj = Trajectory::fastest(start, goal, &self.limits, fraction)?;
        log::trace!(
            "move of {:.3} s: {:.3?} rad",
            traj.duration,
            std::array::from_fn::<f64, 6, _>(|i| goal[i] - start[i])
        );
        self.follow(&traj)?;
        Ok(traj)
    }
}
