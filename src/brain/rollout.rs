//! Rollouts of a swing in the brain's imagined world ([`Twin`]). A rollout
//! starts from what the robot senses and believes, moves the imagined arm
//! to the swing's wind-up, swings and lets go. The move to the wind-up is
//! four fifths of a rollout's steps and the same for every swing a plan
//! compares from one wind-up (and for its let-go probes), so it is imagined
//! once per start and wind-up pose and kept as a snapshot: the next rollout
//! from there restores it and goes on bit for bit as a replay would. Where
//! the arm already waits at the wind-up as the plan is made (the usual
//! case, [`crate::brain::throw::wind_up_pose`]), nothing of it is imagined:
//! the rollouts start from the wound-up arm as sensed.

use crate::brain::clearance;
use crate::brain::control::JointController;
use crate::brain::kinematics::Joints;
use crate::brain::runner::{FINGERS_OPEN, Memory, Runner};
use crate::brain::throw::{Belief, Swing, accelerate, follow_through_until, wind_up};
use crate::brain::timeline::Phase;
use crate::brain::twin::{ImaginedFlight, Twin, TwinSnapshot, TwinStart};
use crate::error::Result;
use crate::io::Command;
use nalgebra::Vector3;

/// The brain's imagined world and the last wind-up it imagined there.
#[derive(Debug)]
pub struct Imagination {
    twin: Twin,
    wind_up: Option<WindUp>,
}

/// An imagined arm held at a wind-up: where it started from, and the
/// imagined world and runner at its end.
#[derive(Debug)]
struct WindUp {
    key: WindUpKey,
    memory: Memory,
    snapshot: TwinSnapshot,
}

/// Everything an imagined wind-up depends on: equal keys, equal wind-ups.
#[derive(Debug, Clone, PartialEq)]
struct WindUpKey {
    start: TwinStart,
    hold: Joints,
    fingers: [f64; 3],
    controller: JointController,
    lift: Option<Joints>,
    pose: Joints,
}

/// Where an imagined swing goes on from: the imagined runner's memory
/// there, its next tick (1: the swing's first) and how late the imagined
/// hand lets go.
struct SwingFrom {
    memory: Memory,
    tick: usize,
    let_go_late: f64,
}

/// One rollout's outcome: where the imagined ball comes down through the
/// rims' height (if it does) and its flight once free (if it let go).
pub type Outcome = (Option<Vector3<f64>>, Option<ImaginedFlight>);

impl Imagination {
    pub fn new(twin: Twin) -> Imagination {
        Imagination { twin, wind_up: None }
    }

    /// Lets go of the kept wind-up (a whole imagined world: a model and
    /// its data), once the plan it served is made; the next plan imagines
    /// its own.
    pub fn forget_wind_up(&mut self) {
        self.wind_up = None;
    }

    /// The imagined world.
    pub fn twin(&self) -> &Twin {
        &self.twin
    }

    /// One rollout of `swing` from what `runner` senses and `belief` holds,
    /// the fingers opening `finger_lead` s before the release instant and
    /// the imagined hand letting go `late` s after the belief expects it to
    /// (0 but for the let-go probes), to the rims' height `rim_z`.
    pub fn rollout(
        &mut self,
        runner: &Runner,
        belief: &Belief,
        swing: &Swing,
        finger_lead: f64,
        rim_z: f64,
        late: f64,
    ) -> Result<Outcome> {
        let memory = self.wind_up(runner, belief, swing)?;
        let from = SwingFrom {
            memory,
            tick: 1,
            let_go_late: belief.expected_let_go_late() + late,
        };
        self.swing_on(from, swing, finger_lead, rim_z)
    }

    /// The imagined swing from `from` on (the twin in the state `from.memory`
    /// was taken in): its ticks to the release instant, the brake, and the
    /// flight to the rims' height `rim_z`, the hand letting go
    /// `from.let_go_late` s after its nominal latency.
    fn swing_on(&mut self, from: SwingFrom, swing: &Swing, finger_lead: f64, rim_z: f64) -> Result<Outcome> {
        let twin = &mut self.twin;
        twin.expect_let_go_late(from.let_go_late);
        let clear = std::cell::Cell::new(false);
        let released = {
            let mut watching = twin.watching(&clear);
            let mut r = Runner::resume(&mut watching, from.memory);
            if from.tick == 1 {
                r.enter(Phase::Swing);
            }
            accelerate(&mut r, swing, finger_lead, from.tick..=swing.to_release())?;
            // The brake only while the ball is within the hand's reach.
            follow_through_until(&mut r, swing, || clear.get())?
        };
        let crossing = twin.fly_to(rim_z, 3.0, &Command::hold(FINGERS_OPEN))?;
        Ok((crossing, twin.flight_since(released)))
    }

    /// Rollouts of `swing` as [`Self::rollout`]'s, the imagined hand
    /// letting go each of `lates` (s) after the belief expects it to: their
    /// outcomes (the one let go `late` 0 is the rollout's own). Until the
    /// earliest of them lets go they are one swing, so that part is
    /// imagined once and kept: each goes on from there bit for bit as its
    /// own rollout would (a tick or two to the release instant and the
    /// brake, not the whole swing).
    pub fn let_go_at(
        &mut self,
        runner: &Runner,
        belief: &Belief,
        swing: &Swing,
        finger_lead: f64,
        rim_z: f64,
        lates: &[f64],
    ) -> Result<Vec<Outcome>> {
        let earliest = lates.iter().copied().fold(f64::INFINITY, f64::min);
        let memory = self.wind_up(runner, belief, swing)?;
        let shared = self.shared_until(swing, finger_lead, belief, earliest);
        let mut imagined = Runner::resume(&mut self.twin, memory);
        imagined.enter(Phase::Swing);
        accelerate(&mut imagined, swing, finger_lead, 1..=shared)?;
        let memory = imagined.memory();
        let snapshot = self.twin.snapshot()?;
        let mut outcomes = Vec::with_capacity(lates.len());
        for &late in lates {
            self.twin.restore(&snapshot)?;
            let from = SwingFrom {
                memory: memory.clone(),
                tick: shared + 1,
                let_go_late: belief.expected_let_go_late() + late,
            };
            outcomes.push(self.swing_on(from, swing, finger_lead, rim_z)?);
        }
        Ok(outcomes)
    }

    /// The swing's last tick before any hand letting go `earliest` s after
    /// the belief could have let go: the open command waits out the
    /// latency, then the imagined hand its own (a tick's margin).
    fn shared_until(&self, swing: &Swing, finger_lead: f64, belief: &Belief, earliest: f64) -> usize {
        let open = swing.fingers_open_at(finger_lead);
        let let_go = self.twin.let_go_ticks(belief.expected_let_go_late() + earliest);
        let first_free = open + belief.latency_ticks + let_go;
        first_free.saturating_sub(3).min(swing.to_release())
    }

    /// The imagined arm held at `swing`'s wind-up, from the snapshot if this
    /// start and pose were imagined last, else imagined (and kept); returns
    /// the imagined runner's memory there.
    fn wind_up(&mut self, runner: &Runner, belief: &Belief, swing: &Swing) -> Result<Memory> {
        let mut start = twin_start(runner, belief);
        // An imagined move to the wind-up (a plan made before it) may pass
        // the ball too: it is imagined then.
        let at_wind_up = runner.hold == swing.wind_up && belief.lift.is_none();
        let radius = self.twin.scene().ball_kind.radius();
        start.other_ball = start
            .other_ball
            .filter(|&ball| !at_wind_up || swing_may_touch(swing, ball, radius));
        let key = WindUpKey {
            start,
            hold: runner.hold,
            fingers: runner.fingers,
            controller: runner.controller.clone(),
            lift: belief.lift,
            pose: swing.wind_up,
        };
        if let Some(w) = self.wind_up.as_ref().filter(|w| w.key == key) {
            self.twin.restore(&w.snapshot)?;
            return Ok(w.memory.clone());
        }
        self.twin.reset(&key.start)?;
        let mut r = Runner::new(&mut self.twin, runner.limits);
        r.controller = key.controller.clone();
        r.latency_ticks = belief.latency_ticks;
        r.hold = key.hold;
        r.fingers = key.fingers;
        wind_up(&mut r, swing.wind_up, key.lift)?;
        let memory = r.memory();
        // One snapshot per plan: a new anchor's wind-up is copied into it.
        let snapshot = match self.wind_up.take() {
            Some(mut old) => {
                self.twin.snapshot_into(&mut old.snapshot)?;
                old.snapshot
            }
            None => self.twin.snapshot()?,
        };
        self.wind_up = Some(WindUp {
            key,
            memory: memory.clone(),
            snapshot,
        });
        Ok(memory)
    }
}

/// How close (m) the arm's model ([`clearance::distance_to_arm`], its
/// links all as thick as the thickest) may pass a ball on the table for the
/// twin to imagine that ball.
const TOUCH_MARGIN: f64 = 0.05;

/// How much further from its wind-up than a plan's first swing the others
/// of the plan may run (joint-space path length): the path grows as the
/// scale squared, so twice covers a scale 1.4 times the first's, where the
/// Newton steps move it by a few percent.
const SWING_STRETCH: f64 = 2.0;

/// Whether a swing from `swing`'s wind-up, as long as `swing`'s whole path
/// (the brake included) stretched [`SWING_STRETCH`] times, brings the arm
/// within [`TOUCH_MARGIN`] of a ball of `radius` at `ball`. A ball no swing
/// can touch changes nothing imagined but the cost (its resting contact
/// is half of the imagined solver's rows while the weld holds the other),
/// so the twin leaves it out.
pub(crate) fn swing_may_touch(swing: &Swing, ball: Vector3<f64>, radius: f64) -> bool {
    let end = swing.follow_through_end();
    let far: Joints = std::array::from_fn(|i| swing.wind_up[i] + SWING_STRETCH * (end[i] - swing.wind_up[i]));
    let closest = clearance::closest_approach(&swing.wind_up, &far, &ball);
    log::trace!("the swing passes the other ball {:.3} m off", closest - radius);
    closest < radius + TOUCH_MARGIN
}

/// Where the imagined world starts: the encoders, the commands on their
/// way, the held ball where it is believed to be.
fn twin_start(runner: &Runner, belief: &Belief) -> TwinStart {
    TwinStart {
        observation: runner.sense(),
        ball_in_ee: belief.ball_in_ee,
        other_ball: belief.other_ball,
        last_command: runner.last_command(),
        latency_ticks: belief.latency_ticks,
        in_flight: runner.recent_commands(belief.latency_ticks + 1),
    }
}
