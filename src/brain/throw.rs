//! Throwing: plan a joint-velocity swing whose release state lands the ball
//! in a chosen cup, with air drag, and execute it by switching the grasp
//! weld off at the planned simulation step.
//!
//! The brain knows the cups' rims as it saw them, its own joint encoders,
//! where it believes the ball sits in its hand (from the detection at the
//! grasp), and nominal physical constants. It plans in two stages:
//! 1. the flight model (`ballistics`, MuJoCo's drag law) gives the swing
//!    speed for the nominal release state;
//! 2. rollouts of the whole throw in its imagined world ([`Twin`]: its own
//!    model file set to its beliefs — arm state from its encoders, the ball
//!    where it believes it is) correct for the servos' tracking lag and the
//!    hand's influence at release: Newton steps on the scale with the
//!    flight model's slope, the aim turned for the miss across and for the
//!    scale's own sideways pull; they stop within the tolerance, or once
//!    two rollouts in a row find nothing better.
//!
//! Release: the fingers are commanded open the gripper's nominal latency
//! before the swing reaches its release state; the world's hand lets go
//! when its fingers have opened (the brain cannot release a ball directly).

use crate::brain::ballistics::{BallState, FlightModel};
use crate::brain::capture::{self, RimContact};
use crate::brain::kinematics::{self, Joints};
use crate::brain::knowledge;
use crate::brain::let_go::{self, Probe};
use crate::brain::limits::Limits;
use crate::brain::rollout::{Imagination, Outcome};
use crate::brain::runner::{FINGERS_OPEN, Runner};
use crate::brain::timeline::Phase;
use crate::brain::twin::{ImaginedFlight, Twin};
use crate::error::{Error, LimitKind, Result, Unreachable};
use crate::plant::{BallKind, check_cup};
use nalgebra::{Isometry3, Point3, Vector2, Vector3, Vector6};

/// Lateral offset of the throw plane from the base axis: with θ5 = −π/2 the
/// grip point lies 0.11 m to the side of the arm's plane (Table 1: joint 5 at y = 0.11).
const PLANE_OFFSET: f64 = 0.11;

/// The long throw's release, designed with `brain::reach` (the search in
/// `tests/reach.rs`): the pose (base at zero) and elevation whose fastest
/// release along the throw within every joint's speed limit carries the
/// seed ball farthest, with the ball 0.3 m up, the arm 8 cm over the table
/// at release and 5 cm all along the swing. Wrist 3 turns a gap between two
/// fingers towards the way the ball leaves the hand.
pub const LONG_RELEASE: LongRelease = LongRelease {
    pose: [0.0, -1.9145, -0.0946, -1.1232, -1.0261, -1.7207],
    elevation_deg: 30.0,
};

/// A release pose (base at zero) and the elevation of the throw from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongRelease {
    pub pose: Joints,
    pub elevation_deg: f64,
}

/// A swing's shape: its release pose with the base at zero and its joint
/// speeds at scale 1. The base turns the whole shape to aim (a turn about
/// the base axis turns the release state with it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingShape {
    pub kind: SwingKind,
    pub release: Joints,
    /// Joint speeds at scale 1: `fraction` of `rate`.
    pub rate: Joints,
    pub fraction: f64,
    /// How far the release direction's line passes to the left of the base
    /// axis (m): the base turns this much further right to aim.
    pub plane_offset: f64,
}

/// Which joints swing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SwingKind {
    /// Shoulder, elbow and wrist 1 in the arm's plane (the seed's swing).
    Arm,
    /// Every joint, for the fastest release along the throw.
    Full,
}

/// The aim offset (rad) each swing kind's last plan settled on: where the
/// next plan of that kind starts its Newton steps. The long swing's
/// flight-model aim is 5–6 cm a metre aside (its ball rides the hand about
/// 50 ms past the release instant while the arm brakes, which the flight
/// model does not see); the arm's is within a millimetre.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AimPriors {
    pub arm: Option<f64>,
    pub full: Option<f64>,
}

impl AimPriors {
    pub fn of(&self, kind: SwingKind) -> Option<f64> {
        match kind {
            SwingKind::Arm => self.arm,
            SwingKind::Full => self.full,
        }
    }

    pub fn learn(&mut self, kind: SwingKind, aim_offset: f64) {
        match kind {
            SwingKind::Arm => self.arm = Some(aim_offset),
            SwingKind::Full => self.full = Some(aim_offset),
        }
    }

    /// The aim a plan of `kind` starts from, if it is known well enough
    /// to wind up for before planning (the plan's swings then keep that
    /// wind-up): the arm's swing always, the long one after a plan.
    fn known_for_wind_up(&self, kind: SwingKind) -> Option<f64> {
        match kind {
            SwingKind::Arm => Some(self.arm.unwrap_or(0.0)),
            SwingKind::Full => self.full,
        }
    }
}

impl SwingShape {
    /// Shoulder, elbow and wrist 1 at `speed_fraction` of their limits to
    /// `release_shape`; the other joints hold.
    pub fn arm(cfg: &ThrowConfig, limits: &Limits) -> SwingShape {
        let [s2, s3, s4] = cfg.release_shape;
        SwingShape {
            kind: SwingKind::Arm,
            release: [0.0, s2, s3, s4, -std::f64::consts::FRAC_PI_2, cfg.release_wrist3],
            rate: std::array::from_fn(|i| if (1..4).contains(&i) { limits.speed[i] } else { 0.0 }),
            fraction: cfg.speed_fraction,
            plane_offset: PLANE_OFFSET,
        }
    }

    /// Every joint, at `speed_fraction` of the fastest release along the
    /// throw from `r` that the speed limits allow (`reach::exact_speed`).
    pub fn full(r: &LongRelease, speed_fraction: f64, limits: &Limits) -> Option<SwingShape> {
        let e = r.elevation_deg.to_radians();
        let u = Vector3::new(e.cos(), 0.0, e.sin());
        let (_, qd) = crate::brain::reach::exact_speed(&r.pose, &u, limits)?;
        Some(SwingShape {
            kind: SwingKind::Full,
            release: r.pose,
            rate: qd,
            fraction: speed_fraction,
            plane_offset: kinematics::grip_position(&r.pose).y,
        })
    }

    /// The shapes to try, shortest swing first: the arm's (unless the
    /// configuration rules it out), then (if it has one) the long throw's.
    pub fn all(cfg: &ThrowConfig, limits: &Limits) -> Vec<SwingShape> {
        let arm = cfg.arm_swing.then(|| SwingShape::arm(cfg, limits));
        let long = cfg
            .long_release
            .and_then(|r| SwingShape::full(&r, cfg.speed_fraction, limits));
        arm.into_iter().chain(long).collect()
    }
}

/// Parameters of the throw.
#[derive(Debug, Clone)]
pub struct ThrowConfig {
    /// Release speed of joints 2–4 as a fraction of their speed limits, at scale 1.
    pub speed_fraction: f64,
    /// Acceleration of the swing as a fraction of the acceleration limits.
    pub accel_fraction: f64,
    /// Shoulder, elbow, wrist 1 angles at release (rad): arm up and slightly back.
    pub release_shape: [f64; 3],
    /// Wrist 3 angle at release (rad): turns a gap between two fingers
    /// towards the way the ball leaves the hand.
    pub release_wrist3: f64,
    /// The fingers open this long before release (s).
    pub finger_lead: f64,
    /// Planning rollouts in the copy of the simulation.
    pub iterations: usize,
    /// Stop refining when the predicted miss is below this (m).
    pub tolerance: f64,
    /// Whether the arm's swing is tried (false: only the long one).
    pub arm_swing: bool,
    /// The swing over every joint for cups the arm's swing cannot reach.
    pub long_release: Option<LongRelease>,
    /// How long after the release instant the hand is to let go (s), once
    /// its lateness is believed ([`let_go::MARGIN`]).
    pub let_go_margin: f64,
    /// Whether the ball is to come down past the rim's centre, in the
    /// middle of the crossings that go in for the way it meets a rim
    /// ([`capture`]), rather than on the centre.
    pub past_centre: bool,
}

impl Default for ThrowConfig {
    fn default() -> Self {
        ThrowConfig {
            speed_fraction: 0.99,
            accel_fraction: 0.9,
            release_shape: [-1.75, -0.25, -1.18],
            release_wrist3: 0.0,
            // Opening takes the fingers about 0.1 s; later, a finger tip can
            // still clip the leaving ball.
            finger_lead: 0.15,
            iterations: 8,
            tolerance: 0.002,
            arm_swing: true,
            long_release: Some(LONG_RELEASE),
            let_go_margin: let_go::MARGIN,
            past_centre: true,
        }
    }
}

/// The lateness (s) a hand of unknown lateness may let go with, the
/// Jaco's 0-10 ms cycle, and the weights of their landings in its mean
/// (the trapezoid rule over the cycle, uniform in it).
pub const UNKNOWN_LET_GO: [(f64, f64); 5] = [
    (0.0, 0.125),
    (0.0025, 0.25),
    (0.005, 0.25),
    (0.0075, 0.25),
    (0.010, 0.125),
];

/// A swing: rest at `wind_up`, constant acceleration to the release state,
/// constant deceleration to rest after it; the base may turn a little
/// further on the way (`aim`: the aim's correction once the arm is wound up).
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    pub wind_up: Joints,
    pub release: Joints,
    pub release_qd: Joints,
    /// How much further (rad) the base turns by the release, in a smooth
    /// step over the acceleration (at rest at both of its ends); included in
    /// `release`.
    pub aim: f64,
    /// Steps of acceleration, then of coasting at the release speed
    /// (release after the last), then of deceleration.
    pub accel_steps: usize,
    pub coast_steps: usize,
    pub decel_steps: usize,
    pub dt: f64,
}

impl Swing {
    /// The swing through (`release`, `release_qd`), as short as the
    /// acceleration limits allow; refused if it breaks a speed or range limit.
    pub fn new(
        release: Joints,
        release_qd: Joints,
        limits: &Limits,
        accel_fraction: f64,
        dt: f64,
    ) -> Result<Swing> {
        let steps = accel_steps(&release_qd, limits, accel_fraction, dt)?;
        let tt = steps as f64 * dt;
        let wind_up: Joints = std::array::from_fn(|i| release[i] - release_qd[i] * tt / 2.0);
        Swing::checked(wind_up, release, release_qd, 0.0, steps, limits, dt)
    }

    /// The swing from rest at `wind_up` through `release` at `release_qd`
    /// (its base turned `aim` further by then), accelerating as that
    /// needs: the swings a plan compares from one wind-up, faster or slower
    /// through the same release pose. `release` − `wind_up` must lie along
    /// `release_qd` (as a [`Swing::new`]'s do). Refused if it breaks a
    /// speed, acceleration or range limit.
    pub fn from_wind_up(
        wind_up: Joints,
        release: Joints,
        release_qd: Joints,
        aim: f64,
        limits: &Limits,
        dt: f64,
    ) -> Result<Swing> {
        // The fastest joint sets the time: from rest, constant acceleration
        // covers the distance at half the release speed.
        let b = (0..6)
            .max_by(|&i, &j| release_qd[i].abs().total_cmp(&release_qd[j].abs()))
            .unwrap_or(0);
        let t = 2.0 * (release[b] - wind_up[b]) / release_qd[b];
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::Limit {
                joint: b + 1,
                kind: LimitKind::Speed,
                value: release_qd[b],
                limit: limits.speed[b],
            });
        }
        let steps = (t / dt).round().max(1.0) as usize;
        let tt = steps as f64 * dt;
        for (i, qd) in release_qd.iter().map(|v| v.abs()).enumerate() {
            limits.check(i, LimitKind::Speed, qd)?;
            limits.check(i, LimitKind::Acceleration, qd / tt)?;
        }
        let mut release: Joints = std::array::from_fn(|i| wind_up[i] + release_qd[i] * tt / 2.0);
        release[0] += aim;
        // The smooth step's peak speed and acceleration come on top of the
        // base's own (bounds: 1.5 a / T and 6 a / T²).
        limits.check(0, LimitKind::Speed, release_qd[0].abs() + 1.5 * aim.abs() / tt)?;
        limits.check(
            0,
            LimitKind::Acceleration,
            release_qd[0].abs() / tt + 6.0 * aim.abs() / (tt * tt),
        )?;
        Swing::checked(wind_up, release, release_qd, aim, steps, limits, dt)
    }

    /// The swing between these states, its ends checked against the ranges.
    fn checked(
        wind_up: Joints,
        release: Joints,
        release_qd: Joints,
        aim: f64,
        steps: usize,
        limits: &Limits,
        dt: f64,
    ) -> Result<Swing> {
        let tt = steps as f64 * dt;
        let end: Joints = std::array::from_fn(|i| release[i] + release_qd[i] * tt / 2.0);
        for i in 0..6 {
            limits.check_position(i, wind_up[i])?;
            limits.check_position(i, end[i])?;
        }
        Ok(Swing {
            wind_up,
            release,
            release_qd,
            aim,
            accel_steps: steps,
            coast_steps: 0,
            decel_steps: steps,
            dt,
        })
    }

    /// The same swing, released after `coast` s at constant speed (the
    /// wind-up moves back accordingly); refused if that leaves a joint range.
    pub fn with_coast(mut self, coast: f64, limits: &Limits) -> Result<Swing> {
        let steps = (coast / self.dt).round().max(0.0) as usize;
        let t = steps as f64 * self.dt;
        for i in 0..6 {
            self.wind_up[i] -= self.release_qd[i] * t;
            limits.check_position(i, self.wind_up[i])?;
        }
        self.coast_steps = steps;
        Ok(self)
    }

    /// The swing's ticks to the release instant.
    pub fn to_release(&self) -> usize {
        self.accel_steps + self.coast_steps
    }

    /// The first tick at which the fingers are commanded open, for a lead
    /// of `finger_lead` s before the release instant (1 if it is longer
    /// than the swing).
    pub fn fingers_open_at(&self, finger_lead: f64) -> usize {
        let lead = (finger_lead / self.dt).round() as usize;
        (self.to_release() + 1).saturating_sub(lead).max(1)
    }

    fn duration(&self) -> f64 {
        self.accel_steps as f64 * self.dt
    }

    /// Desired state `k` steps after the swing starts, up to the release.
    fn accel(&self, k: usize) -> (Joints, Joints) {
        let tt = self.duration();
        let t = (k as f64 * self.dt).min(tt);
        let coast = (k as f64 * self.dt - tt).max(0.0);
        let mut q: Joints = std::array::from_fn(|i| {
            self.wind_up[i] + 0.5 * self.release_qd[i] / tt * t * t + self.release_qd[i] * coast
        });
        let mut qd: Joints = std::array::from_fn(|i| self.release_qd[i] * t / tt);
        if self.aim != 0.0 {
            let tau = t / tt;
            q[0] += self.aim * tau * tau * (3.0 - 2.0 * tau);
            qd[0] += self.aim * 6.0 * tau * (1.0 - tau) / tt;
        }
        (q, qd)
    }

    /// Desired state `k` steps into the deceleration phase.
    fn decel(&self, k: usize) -> (Joints, Joints) {
        let t = k as f64 * self.dt;
        let tt = self.decel_steps as f64 * self.dt;
        (
            std::array::from_fn(|i| self.release[i] + self.release_qd[i] * (t - 0.5 * t * t / tt)),
            std::array::from_fn(|i| self.release_qd[i] * (1.0 - t / tt)),
        )
    }

    /// Where the follow-through stops: the arm's pose once the swing is done.
    pub fn follow_through_end(&self) -> Joints {
        self.decel(self.decel_steps).0
    }
}

/// Steps of a swing's acceleration to `release_qd`: the slowest joint's at
/// `accel_fraction` of its limit; refused if a speed breaks its limit.
fn accel_steps(release_qd: &Joints, limits: &Limits, accel_fraction: f64, dt: f64) -> Result<usize> {
    let mut t: f64 = 0.0;
    for (i, qd) in release_qd.iter().map(|v| v.abs()).enumerate() {
        limits.check(i, LimitKind::Speed, qd)?;
        t = t.max(qd / (accel_fraction * limits.accel[i]));
    }
    Ok((t / dt).ceil().max(1.0) as usize)
}

/// What the robot believes about the ball it holds and the other balls.
#[derive(Debug, Clone)]
pub struct Belief {
    /// Ball centre in the ee frame (M), from the detection at the grasp.
    pub ball_in_ee: Vector3<f64>,
    /// Where the brain believes each cup's rim centre is (0 = apex).
    pub cups: Vec<Vector3<f64>>,
    /// Where the other ball was detected, if it was.
    pub other_ball: Option<Vector3<f64>>,
    /// The command latency it measured (control ticks).
    pub latency_ticks: usize,
    /// How late (s) it believes its hand lets go after the gripper's
    /// nominal latency, learned from watched throws: `None` before any.
    pub let_go_late: Option<f64>,
    /// The pick's lift, if it is still to be made: the hand lifts the ball
    /// off the table on its way to the wind-up, turning towards it before
    /// it stops (the lift blended into the wind-up).
    pub lift: Option<Joints>,
}

impl Belief {
    /// The lateness (s) an imagined hand lets go with: what the watched
    /// throws say, the nominal (0) before any.
    pub fn expected_let_go_late(&self) -> f64 {
        self.let_go_late.unwrap_or(0.0)
    }
}

/// The planned throw.
#[derive(Debug, Clone)]
pub struct ThrowPlan {
    pub cup: usize,
    /// Which joints swing.
    pub kind: SwingKind,
    pub swing: Swing,
    /// Speed scale (1 = `speed_fraction` of the limits) and aim correction (rad).
    pub scale: f64,
    pub aim_offset: f64,
    /// Nominal release state of the ball (from kinematics and the belief).
    pub release_pos: Vector3<f64>,
    pub release_vel: Vector3<f64>,
    /// Where the ball is to pass the rim's height: the believed rim centre,
    /// or past it ([`ThrowConfig::past_centre`]).
    pub aim_point: Vector3<f64>,
    /// Predicted miss of the aim point at rim height in the final rollout (m).
    pub predicted_miss: f64,
    pub rollouts: usize,
    /// The chosen rollout's flight, to the rims' height (`None` for a
    /// planner without rollouts): when the hand lets go and where the
    /// ball then is, which the set-points' nominal release state is not
    /// where a fast wrist carries the ball on for some milliseconds.
    pub imagined: Option<ImaginedFlight>,
    /// How long before the release instant the fingers are commanded open
    /// (s): the gripper's nominal latency plus the lateness believed, less
    /// the margin.
    pub finger_lead: f64,
    /// The chosen swing's imagined flights let go at other times, its own
    /// among them, once [`ThrowPlanner::probe_let_go`] has imagined them
    /// (empty before, and for a planner without rollouts): what a late
    /// let-go would have thrown.
    pub probes: Vec<Probe>,
    /// Whether the chosen swing is beside a cliff in the hand's response
    /// ([`LET_GO_JUMP`] within [`NEAR_CLIFF`] of its scale).
    pub beside_cliff: bool,
}

/// Two rollouts of one swing shape whose imagined balls fly free this far
/// apart in time (s) let go differently. The arm's swing flies free 6–8 ms
/// after its release instant (the let-go margin and the fingers' last
/// contact); near its fastest, a finger can catch the ping-pong ball and
/// push it for 70 ms, landing it 4–6 cm aside. (The long swing's fingers
/// carry the ball for 60 ms every time: no jump, no cliff.)
pub const LET_GO_JUMP: f64 = 0.02;

/// A jump in the let-go this close (in scale: the release speed's
/// fraction) to the chosen swing puts it beside a cliff: the world's hand
/// is not the twin's, and a swing clean in the twin 0.15 % below a caught
/// one was caught in the world 21 times in a row (a ping-pong game on the
/// seed table, seed 3775962213208117092, before this check).
pub const NEAR_CLIFF: f64 = 0.01;

fn unreachable(target: &Vector3<f64>, reason: Unreachable) -> Error {
    Error::Unreachable {
        target: [target.x, target.y, target.z],
        reason,
    }
}

/// The release speed, along the fastest allowed release's direction, that
/// the flight model needs to come down on the rim; `None` beyond 8× (for
/// the out-of-reach report only).
fn needed_speed(
    flight: &FlightModel,
    fastest: &BallState,
    rim: &Vector3<f64>,
    dir: &Vector3<f64>,
    dt: f64,
) -> Option<f64> {
    let reaches = |k: f64| {
        let s = BallState {
            vel: fastest.vel * k,
            omega: fastest.omega * k,
            ..*fastest
        };
        flight
            .cross_descending(&s, rim.z, dt, 10.0)
            .is_some_and(|(c, _)| (c.pos - rim).dot(dir) >= 0.0)
    };
    let (mut lo, mut hi) = (1.0, 1.25);
    while !reaches(hi) {
        (lo, hi) = (hi, hi * 1.25);
        if hi > 8.0 {
            return None;
        }
    }
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if reaches(mid) { hi = mid } else { lo = mid }
    }
    Some(hi * fastest.vel.norm())
}

/// Base angle that puts the throw plane, `offset` to the left of the base
/// axis, through the cup (seed: θ1 = β − α).
fn aim(cup: &Vector3<f64>, offset: f64) -> Result<f64> {
    let l = cup.xy().norm();
    if l <= offset.abs() {
        return Err(unreachable(
            cup,
            Unreachable::InsideWristOffset {
                distance: l,
                offset: offset.abs(),
            },
        ));
    }
    Ok(cup.y.atan2(cup.x) - (offset / l).asin())
}

/// The swing of `shape` at `scale`, aimed at `cup` and turned `aim_offset`
/// further.
fn swing_for(
    cup: &Vector3<f64>,
    scale: f64,
    aim_offset: f64,
    shape: &SwingShape,
    cfg: &ThrowConfig,
    limits: &Limits,
    dt: f64,
) -> Result<Swing> {
    let mut release = shape.release;
    release[0] += aim(cup, shape.plane_offset)? + aim_offset;
    let qd = shape.rate.map(|v| scale * shape.fraction * v);
    Swing::new(release, qd, limits, cfg.accel_fraction, dt)
}

/// Nominal release state of the believed ball for a swing.
pub fn nominal_release(swing: &Swing, belief: &Belief) -> BallState {
    let t: Isometry3<f64> = kinematics::forward(&swing.release);
    let p = (t * Point3::from(belief.ball_in_ee)).coords;
    let tw = kinematics::space_jacobian(&swing.release) * Vector6::from_row_slice(&swing.release_qd);
    let w = Vector3::new(tw[0], tw[1], tw[2]);
    let v = Vector3::new(tw[3], tw[4], tw[5]) + w.cross(&p);
    BallState {
        pos: p,
        vel: v,
        omega: w,
    }
}

/// The move to the wind-up uses this fraction of the limits (the rest is
/// the position loop's), and the arm is still there this long (s) before
/// it accelerates: the swing starts from rest.
const WIND_UP_SPEED: f64 = 0.9;
const WIND_UP_HOLD: f64 = 0.05;

/// Executes a swing: to the wind-up (through the pick's `lift` if it is
/// still to be made), accelerate, release, decelerate. Returns the time (the
/// robot's clock) at which the release state is reached: the fingers,
/// opened the gripper's nominal latency before, let go then (the world
/// decides exactly when they do).
pub fn execute_swing(
    runner: &mut Runner,
    swing: &Swing,
    lift: Option<Joints>,
    finger_lead: f64,
) -> Result<f64> {
    wind_up(runner, swing.wind_up, lift)?;
    swing_through(runner, swing, finger_lead)
}

/// The move to the wind-up `pose`, lifting the ball off the table first
/// if `lift` says where to, and the hold there. An arm already held at
/// `pose` with nothing to lift is wound up: it waited there before the
/// plan ([`wind_up_pose`]), and it swings at once.
pub(crate) fn wind_up(runner: &mut Runner, pose: Joints, lift: Option<Joints>) -> Result<()> {
    match lift {
        None if runner.hold == pose => return Ok(()),
        Some(lift) => {
            runner.enter(Phase::Lift);
            runner.move_through(lift, pose, (WIND_UP_SPEED, WIND_UP_SPEED), Phase::WindUp)?;
        }
        None => {
            runner.enter(Phase::WindUp);
            runner.move_to(pose, WIND_UP_SPEED)?;
        }
    }
    runner.wait(WIND_UP_HOLD)
}

/// A swing winds up before it plans only at a stage-1 scale up to this:
/// nearer its fastest, the rollouts (stage 1 is 1–3 % off them) or the
/// cliff check ([`NEAR_CLIFF`]) may end with another shape, and the move
/// from the arm's wind-up to the long swing's cost 0.7 s (ping-pong games
/// on the seed table's back row).
const WIND_UP_FIRST_BELOW: f64 = 1.0 - 2.0 * NEAR_CLIFF;

/// Where the arm is to wait while the throw at `cup` is planned: the
/// wind-up of the first swing shape (in [`plan_throw`]'s order) whose
/// flight-model swing reaches the cup, with its kind; `None` if none does.
/// Every rollout of that shape's plan starts from this wind-up, so
/// planning once the arm is there imagines no move to it: the rollouts
/// start from the wound-up arm as sensed, not from an imagined wind-up
/// under nominal servos (a fifth of a plan's imagined steps, and the one
/// part of each rollout the robot can simply measure instead).
/// The pose is `None` where that shape's aim is not known well enough
/// ([`AimPriors`]): the plan is then made first, and the arm winds up for
/// the swing it chose.
pub fn wind_up_pose(
    runner: &Runner,
    ball: BallKind,
    cup: usize,
    belief: &Belief,
    cfg: &ThrowConfig,
    priors: &AimPriors,
) -> Option<(Option<Joints>, SwingKind)> {
    check_cup(cup, belief.cups.len()).ok()?;
    for shape in SwingShape::all(cfg, &runner.limits) {
        let mut aiming = Aiming::new(runner, ball, cup, belief, cfg, &shape);
        // As in `plan_throw`: out of reach, the next shape; any other
        // error is the plan's to report.
        let scale = match aiming.stage_one() {
            Err(Error::OutOfReach { .. }) => continue,
            Err(_) => return Some((None, shape.kind)),
            Ok(scale) => scale,
        };
        let pose = priors
            .known_for_wind_up(shape.kind)
            .filter(|_| scale <= WIND_UP_FIRST_BELOW)
            .and_then(|aim| aiming.swing_for(scale, aim).ok())
            .map(|swing| swing.wind_up);
        return Some((pose, shape.kind));
    }
    None
}

/// The swing from its wind-up: accelerate, release, decelerate; returns
/// the release instant.
pub(crate) fn swing_through(runner: &mut Runner, swing: &Swing, finger_lead: f64) -> Result<f64> {
    runner.enter(Phase::Swing);
    accelerate(runner, swing, finger_lead, 1..=swing.to_release())?;
    follow_through(runner, swing)
}

/// The swing's `ticks` (1 is its first) up to the release instant, the
/// fingers commanded open `finger_lead` s before it.
pub(crate) fn accelerate(
    runner: &mut Runner,
    swing: &Swing,
    finger_lead: f64,
    ticks: std::ops::RangeInclusive<usize>,
) -> Result<()> {
    let open_at = swing.fingers_open_at(finger_lead);
    for k in ticks {
        if k >= open_at {
            runner.fingers = FINGERS_OPEN;
        }
        let (q, qd) = swing.accel(k);
        runner.tick(&q, &qd)?;
    }
    Ok(())
}

/// From the release instant (now) on: the fingers open, the arm brakes to
/// rest; returns the release instant.
pub(crate) fn follow_through(runner: &mut Runner, swing: &Swing) -> Result<f64> {
    follow_through_until(runner, swing, || false)
}

/// [`follow_through`], cut short once `done` says so (an imagined swing
/// whose ball is out of the hand's reach).
pub(crate) fn follow_through_until(
    runner: &mut Runner,
    swing: &Swing,
    done: impl Fn() -> bool,
) -> Result<f64> {
    let t_release = runner.sense().time;
    runner.enter(Phase::FollowThrough);
    runner.fingers = FINGERS_OPEN;
    for k in 1..=swing.decel_steps {
        if done() {
            return Ok(t_release);
        }
        let (q, qd) = swing.decel(k);
        runner.tick(&q, &qd)?;
    }
    runner.hold = swing.follow_through_end();
    Ok(t_release)
}

/// The planned swing's flights let go at [`let_go::PROBES`] against the
/// plan, and its own (`imagined`), for the watch to tell how late the
/// hand truly let go. The probes differ only from the earliest let-go
/// on: they start from the swing imagined once to just before it.
fn late_probes(
    imagination: &mut Imagination,
    runner: &Runner,
    belief: &Belief,
    plan: &ThrowPlan,
    cfg: &ThrowConfig,
) -> Result<Vec<Probe>> {
    let (swing, rim_z, imagined) = (&plan.swing, belief.cups[plan.cup].z, plan.imagined.as_ref());
    let probe = |late: f64, f: &ImaginedFlight| {
        f.start_state().map(|start| Probe {
            late,
            start,
            after: f.let_go_after,
        })
    };
    let mut probes: Vec<Probe> = imagined.and_then(|f| probe(0.0, f)).into_iter().collect();
    let lead = finger_lead(cfg, belief);
    let outcomes = imagination.let_go_at(runner, belief, swing, lead, rim_z, &let_go::PROBES)?;
    for (late, (_, flight)) in let_go::PROBES.into_iter().zip(outcomes) {
        probes.extend(flight.as_ref().and_then(|f| probe(late, f)));
    }
    Ok(probes)
}

/// The fingers' lead for a swing: once a lateness is read, the nominal
/// latency plus that lateness, less the margin (the twin's hand, late by
/// the whole belief, then lets go that margin after the release instant).
/// Less than the nominal where less than the margin is read: the world's
/// arm is not the twin's (its servos' gains differ by up to 10 %, so it
/// reaches the release speed a little later or sooner), and a hand that
/// let go on the instant had its ball pushed 2-5 cm aside at back cups,
/// throw after throw (seed-table games with a hand 0.1-0.3 ms late; these
/// had cleared in 15-16 throws, and clear in 10 with the margin).
///
/// Before any reading, the nominal lead: the hand is then late by anything
/// in the Jaco's 10 ms cycle, 5 ms on average, so the margin is there but
/// for the earliest fifth; with it besides, a hand 9-10 ms late let go
/// 11-12 ms into the arm's braking and fell short onto the front rim
/// (seed-ball first throws 188/200 with the margin, 200/200 without, the
/// same seeds; those 9-10 ms late 5/16 against 16/16).
fn finger_lead(cfg: &ThrowConfig, belief: &Belief) -> f64 {
    match belief.let_go_late {
        Some(late) => cfg.finger_lead + late - cfg.let_go_margin,
        None => cfg.finger_lead,
    }
}

/// Which planner throws.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Planner {
    /// Flight model with drag, refined by rollouts in a copy of the simulation.
    #[default]
    Model,
    /// The seed report's method: a fixed joint speed from the drag-free
    /// projectile equation, released after a fixed 0.5 s delay.
    Seed,
}

/// The seed's delay from the start of the swing to the release (s).
pub const SEED_RELEASE_DELAY: f64 = 0.5;

/// The seed report's throw, reproduced: the speed from the drag-free
/// projectile equation for the nominal release point and direction, no air
/// drag, no correction for the servos, release on a fixed timer.
///
/// The report's final equation (5), v² = D²g / (3gH² + (√3/2)D), does not
/// balance its units (it came from fixing the launch angle at 30° and
/// simplifying wrongly). From its own equations (1)–(4), for a launch angle
/// α, horizontal distance D and drop H (release above target):
/// v² = g D² / (2 cos²α (D tan α + H)); that is what is used here.
pub fn plan_throw_seed(
    runner: &Runner,
    ball: BallKind,
    cup: usize,
    belief: &Belief,
    cfg: &ThrowConfig,
) -> Result<ThrowPlan> {
    check_cup(cup, belief.cups.len())?;
    let rim = belief.cups[cup];
    let limits = runner.limits;
    let dt = runner.period();
    let g = -knowledge::flight_model(ball).gravity.z;
    let shape = SwingShape::arm(cfg, &limits);
    let unit = swing_for(&rim, 1.0, 0.0, &shape, cfg, &limits, dt)?;
    let s = nominal_release(&unit, belief);
    let d = (rim - s.pos).xy().norm();
    let h = s.pos.z - rim.z;
    let alpha = s.vel.z.atan2(s.vel.xy().norm());
    let denom = 2.0 * alpha.cos().powi(2) * (d * alpha.tan() + h);
    if denom <= 0.0 {
        return Err(Error::NoThrow { cup });
    }
    let v = (g * d * d / denom).sqrt();
    let scale = v / s.vel.norm();
    if scale > 1.0 {
        return Err(Error::OutOfReach {
            cup,
            needed: v,
            available: s.vel.norm(),
            speed_fraction: cfg.speed_fraction,
            short: None,
        });
    }
    let swing = swing_for(&rim, scale, 0.0, &shape, cfg, &limits, dt)?;
    let coast = SEED_RELEASE_DELAY - swing.duration();
    let swing = swing.with_coast(coast.max(0.0), &limits)?;
    let n = nominal_release(&swing, belief);
    Ok(ThrowPlan {
        cup,
        kind: shape.kind,
        swing,
        scale,
        aim_offset: 0.0,
        release_pos: n.pos,
        release_vel: n.vel,
        // The seed's method aims at the centre.
        aim_point: rim,
        predicted_miss: f64::NAN,
        rollouts: 0,
        imagined: None,
        finger_lead: cfg.finger_lead,
        probes: Vec::new(),
        beside_cliff: false,
    })
}

/// Plans a throw of the held ball into `cup`: with the arm's swing, or if
/// that cannot reach it or throws beside a cliff ([`ThrowPlan::beside_cliff`]),
/// with the swing over every joint. A plan beside a cliff is taken only
/// where no other shape's is clear of one; out of reach of both, the error
/// gives the long swing's numbers.
pub fn plan_throw(
    runner: &Runner,
    imagination: &mut Imagination,
    cup: usize,
    belief: &Belief,
    cfg: &ThrowConfig,
    priors: &AimPriors,
) -> Result<ThrowPlan> {
    check_cup(cup, belief.cups.len())?;
    let (mut out_of_reach, mut beside_cliff) = (None, None);
    for shape in SwingShape::all(cfg, &runner.limits) {
        let aim = priors.of(shape.kind).unwrap_or(0.0);
        match plan_with(runner, imagination, cup, belief, cfg, &shape, aim) {
            Err(e @ Error::OutOfReach { .. }) => out_of_reach = Some(e),
            Ok(plan) if plan.beside_cliff => {
                log::debug!(
                    "the {:?} swing at scale {:.5} is beside a cliff",
                    plan.kind,
                    plan.scale
                );
                beside_cliff.get_or_insert(plan);
            }
            other => return other,
        }
    }
    beside_cliff.ok_or(out_of_reach.unwrap_or(Error::NoThrow { cup }))
}

/// [`plan_throw`] with one swing shape, its Newton steps starting from
/// the aim offset `aim` (rad).
fn plan_with(
    runner: &Runner,
    imagination: &mut Imagination,
    cup: usize,
    belief: &Belief,
    cfg: &ThrowConfig,
    shape: &SwingShape,
    aim: f64,
) -> Result<ThrowPlan> {
    let ball = imagination.twin().scene().ball_kind;
    let mut aiming = Aiming::new(runner, ball, cup, belief, cfg, shape);
    let scale = aiming.stage_one()?;
    let first = aiming.swing_for(scale, aim)?;
    let refined = match belief.let_go_late {
        Some(_) => aiming.refine(imagination, runner, first, scale, aim, None)?,
        None => aiming.refine_for_any_let_go(imagination, runner, first, scale, aim)?,
    };
    let s = nominal_release(&refined.swing, belief);
    Ok(ThrowPlan {
        cup,
        kind: shape.kind,
        swing: refined.swing,
        scale: refined.scale,
        aim_offset: refined.aim_offset,
        release_pos: s.pos,
        release_vel: s.vel,
        aim_point: aiming.rim,
        predicted_miss: refined.miss,
        rollouts: refined.rollouts,
        imagined: refined.imagined,
        finger_lead: finger_lead(cfg, belief),
        probes: Vec::new(),
        beside_cliff: refined.beside_cliff,
    })
}

/// One cup, one swing shape: what [`plan_with`]'s stages share.
struct Aiming<'a> {
    cup: usize,
    rim: Vector3<f64>,
    shape: &'a SwingShape,
    cfg: &'a ThrowConfig,
    limits: Limits,
    dt: f64,
    belief: &'a Belief,
    flight: FlightModel,
    rim_contact: RimContact,
}

/// The wind-up and release poses that a plan's swings share, and the aim
/// offset they were posed for.
struct Anchor {
    wind_up: Joints,
    release: Joints,
    aim: f64,
}

impl Anchor {
    fn of(swing: &Swing, aim: f64) -> Anchor {
        Anchor {
            wind_up: swing.wind_up,
            release: swing.release,
            aim,
        }
    }
}

/// When a rollout's imagined ball flew free after the release instant (s;
/// NaN if it never let go).
fn free_after(flight: &Option<ImaginedFlight>) -> f64 {
    flight.as_ref().map_or(f64::NAN, |f| f.let_go_after)
}

/// Rollouts in a row that find no better swing before the Newton steps
/// stop. Near the long swing's fastest the imagined landing is rough by
/// millimetres (its ball rides the braking hand about 50 ms, and a scale
/// 5e-4 apart lands 4 mm apart where the slope says 1.3): steps there chase
/// that roughness, which the world has too but not the same, rather than
/// the cup (two of a ten-cup regulation game's first five plans went on
/// for all their 8 rollouts, their misses after the fourth 2.2–6.9 mm, at
/// best 0.13 mm better than the fourth's).
const NO_BETTER_IN_A_ROW: usize = 2;

/// Whether the last [`NO_BETTER_IN_A_ROW`] of `misses` (each rollout's, in
/// order) are all no better than the best before them.
fn stalled(misses: &[f64]) -> bool {
    let Some(split) = misses.len().checked_sub(NO_BETTER_IN_A_ROW).filter(|&n| n > 0) else {
        return false;
    };
    let (before, last) = misses.split_at(split);
    let best = before.iter().copied().fold(f64::INFINITY, f64::min);
    last.iter().all(|&m| m >= best)
}

/// The scales [`NEAR_CLIFF`] either side of `best` (the fastest swing at
/// most) that no rollout in `tried` (scale, let-go) reached or passed:
/// the let-go is checked there, and a jump between is taken to lie within
/// (one cliff, not two close together).
fn cliff_edges(best: f64, tried: &[(f64, f64)]) -> Vec<f64> {
    [1.0, -1.0]
        .into_iter()
        .filter(|side| !tried.iter().any(|(s, _)| side * (s - best) >= NEAR_CLIFF - 1e-9))
        .map(|side| (best + side * NEAR_CLIFF).min(1.0))
        .filter(|edge| (edge - best).abs() > 1e-6)
        .collect()
}

impl Refined {
    /// The same, `n` more rollouts said to have been imagined for it.
    fn with_more_rollouts(self, n: usize) -> Refined {
        Refined {
            rollouts: self.rollouts + n,
            ..self
        }
    }
}

/// The best swing the rollouts found.
struct Refined {
    swing: Swing,
    scale: f64,
    aim_offset: f64,
    miss: f64,
    /// When its imagined ball flew free after the release instant (s).
    free_after: f64,
    imagined: Option<ImaginedFlight>,
    rollouts: usize,
    beside_cliff: bool,
}

impl<'a> Aiming<'a> {
    fn new(
        runner: &Runner,
        ball: BallKind,
        cup: usize,
        belief: &'a Belief,
        cfg: &'a ThrowConfig,
        shape: &'a SwingShape,
    ) -> Aiming<'a> {
        Aiming {
            cup,
            rim: belief.cups[cup],
            shape,
            cfg,
            limits: runner.limits,
            dt: runner.period(),
            belief,
            flight: knowledge::flight_model(ball),
            rim_contact: knowledge::rim_contact(ball),
        }
    }

    /// Stage 1, with the aim moved past the rim's centre where `cfg` says
    /// so: the flight model's scale for the aim point.
    fn stage_one(&mut self) -> Result<f64> {
        let scale = self.scale_in_flight_model()?;
        if !self.cfg.past_centre {
            return Ok(scale);
        }
        let past = self.past_centre(scale)?;
        self.rim += self.axes().0 * past;
        self.scale_in_flight_model()
    }

    /// The horizontal direction to the cup, and its left.
    fn axes(&self) -> (Vector3<f64>, Vector3<f64>) {
        let dir = Vector3::new(self.rim.x, self.rim.y, 0.0).normalize();
        (dir, Vector3::new(-dir.y, dir.x, 0.0))
    }

    /// The shape's swing at `scale` through its release pose, turned
    /// `aim_offset` further.
    fn swing_for(&self, scale: f64, aim_offset: f64) -> Result<Swing> {
        swing_for(
            &self.rim,
            scale,
            aim_offset,
            self.shape,
            self.cfg,
            &self.limits,
            self.dt,
        )
    }

    /// The shape's swing at `scale` from `anchor`'s wind-up through its
    /// release pose, its base turning `aim_offset` further on the way.
    fn swing_from(&self, anchor: &Anchor, scale: f64, aim_offset: f64) -> Result<Swing> {
        let qd = self.shape.rate.map(|v| scale * self.shape.fraction * v);
        let aim = aim_offset - anchor.aim;
        Swing::from_wind_up(anchor.wind_up, anchor.release, qd, aim, &self.limits, self.dt)
    }

    /// Range along the throw direction past the rim of `swing`'s nominal
    /// release, in the flight model.
    fn model_range(&self, swing: &Swing) -> Option<f64> {
        self.model_miss(swing).map(|m| m.x)
    }

    /// Where `swing`'s nominal release comes down at the rim's height in
    /// the flight model, from the rim's centre: along the throw direction
    /// and across it (m).
    fn model_miss(&self, swing: &Swing) -> Option<Vector2<f64>> {
        let s = nominal_release(swing, self.belief);
        let (dir, lateral) = self.axes();
        self.flight
            .cross_descending(&s, self.rim.z, self.dt, 3.0)
            .map(|(c, _)| {
                let d = c.pos - self.rim;
                Vector2::new(d.dot(&dir), d.dot(&lateral))
            })
    }

    /// How far past the rim's centre the flight model's swing at `scale`
    /// should come down ([`capture::past_centre`], from its descent there).
    fn past_centre(&self, scale: f64) -> Result<f64> {
        let s = nominal_release(&self.swing_for(scale, 0.0)?, self.belief);
        let Some((c, _)) = self.flight.cross_descending(&s, self.rim.z, self.dt, 3.0) else {
            return Ok(0.0);
        };
        let descent = (-c.vel.z).atan2(c.vel.xy().norm());
        Ok(capture::past_centre(
            self.flight.radius,
            descent,
            self.rim_contact,
        ))
    }

    /// Stage 1: the scale whose swing the flight model lands on the rim,
    /// by bisection; out of reach if the fastest falls short.
    fn scale_in_flight_model(&self) -> Result<f64> {
        let (mut lo, mut hi) = (0.3, 1.0);
        let fastest = self.swing_for(hi, 0.0)?;
        let top = self
            .model_range(&fastest)
            .ok_or(Error::NoThrow { cup: self.cup })?;
        if top < 0.0 {
            let s = nominal_release(&fastest, self.belief);
            let dir = self.axes().0;
            return Err(Error::OutOfReach {
                cup: self.cup,
                needed: needed_speed(&self.flight, &s, &self.rim, &dir, self.dt).unwrap_or(f64::INFINITY),
                available: s.vel.norm(),
                speed_fraction: self.cfg.speed_fraction,
                short: Some(-top),
            });
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            match self.model_range(&self.swing_for(mid, 0.0)?) {
                Some(r) if r >= 0.0 => hi = mid,
                _ => lo = mid,
            }
        }
        Ok(hi)
    }

    /// Sensitivity of where the ball comes down to the scale of swings
    /// from `anchor`'s wind-up, in the flight model (the rollouts are too
    /// close together to difference reliably): along the throw direction
    /// and across it (m per unit of scale). The ball flies from a release
    /// beside the base's axis ([`PLANE_OFFSET`]), so a faster swing also
    /// moves its landing sideways, by a few percent of the range.
    fn slope(&self, anchor: &Anchor, scale: f64) -> Result<Vector2<f64>> {
        let h = 0.01;
        let miss = |s: f64| -> Result<Option<Vector2<f64>>> {
            Ok(self.model_miss(&self.swing_from(anchor, s, anchor.aim)?))
        };
        Ok(match (miss(scale - h)?, miss(scale)?) {
            (Some(a), Some(b)) if b.x > a.x => (b - a) / h,
            _ => Vector2::new(4.0, 0.0),
        })
    }

    /// Stage 2: Newton steps on rollouts in the imagined world from
    /// `first` (the flight model's swing at `scale`, turned `aim_offset`),
    /// keeping the best.
    /// Every swing tried starts from `first`'s wind-up (a larger scale
    /// releases further along, a turn of the aim turns the base on the
    /// way), so the imagined move there is imagined once ([`Imagination`]
    /// keeps it): each rollout after the first costs a fifth of one.
    fn refine(
        &self,
        imagination: &mut Imagination,
        runner: &Runner,
        first: Swing,
        mut scale: f64,
        mut aim_offset: f64,
        mut known: Option<Outcome>,
    ) -> Result<Refined> {
        let (dir, lateral) = self.axes();
        let mut anchor = Anchor::of(&first, aim_offset);
        let slope = self.slope(&anchor, scale)?;
        let lead = finger_lead(self.cfg, self.belief);
        let mut best: Option<Refined> = None;
        let mut rollouts = 0;
        // Each rollout's scale and when its ball flew free.
        let mut let_go = Vec::new();
        // Each rollout's miss, in order.
        let mut misses = Vec::new();
        // A Newton step past the fastest swing is tried at the fastest first:
        // a step can overshoot; only a fastest swing that still falls short
        // makes the cup out of reach.
        let mut tried_fastest = false;
        for _ in 0..self.cfg.iterations {
            if scale > 1.0 + 1e-9 && !tried_fastest {
                (scale, tried_fastest) = (1.0, true);
            }
            if scale > 1.0 + 1e-9 {
                return Err(self.out_of_reach(scale, aim_offset));
            }
            let swing = match rollouts {
                0 => first.clone(),
                _ => self.swing_near(&mut anchor, scale, aim_offset)?,
            };
            rollouts += 1;
            let (crossing, flight) = match known.take() {
                Some(outcome) if rollouts == 1 => outcome,
                _ => imagination.rollout(runner, self.belief, &swing, lead, self.rim.z, 0.0)?,
            };
            let Some(c) = crossing else {
                scale *= 1.02;
                continue;
            };
            let d = c - self.rim;
            let (along, side) = (d.dot(&dir), d.dot(&lateral));
            let miss = along.hypot(side);
            let free_after = free_after(&flight);
            log::debug!(
                "rollout {rollouts}: scale {scale:.5} aim {aim_offset:.5} -> along {along:.4} side {side:.4}, free {:.1} ms after the release instant",
                free_after * 1e3
            );
            let_go.push((scale, free_after));
            misses.push(miss);
            if best.as_ref().is_none_or(|b| miss < b.miss) {
                best = Some(Refined {
                    swing,
                    scale,
                    aim_offset,
                    miss,
                    free_after,
                    imagined: flight,
                    rollouts: 0,
                    beside_cliff: false,
                });
            }
            if miss < self.cfg.tolerance {
                break;
            }
            if stalled(&misses) {
                log::debug!(
                    "no better swing in {NO_BETTER_IN_A_ROW} rollouts: the best is {:.4} off",
                    best.as_ref().map_or(f64::NAN, |b| b.miss)
                );
                break;
            }
            // The scale's step moves the landing across too (the slope's
            // side): the turn of the aim takes that away with the miss.
            let step = -along / slope.x;
            scale += step;
            aim_offset -= (side + slope.y * step) / self.rim.xy().norm();
        }
        let best = best.ok_or(Error::NoThrow { cup: self.cup })?;
        for edge in cliff_edges(best.scale, &let_go) {
            let swing = self.swing_near(&mut anchor, edge, best.aim_offset)?;
            rollouts += 1;
            let (_, flight) = imagination.rollout(runner, self.belief, &swing, lead, self.rim.z, 0.0)?;
            let free_after = free_after(&flight);
            log::debug!(
                "cliff probe: scale {edge:.5} free {:.1} ms after the release instant",
                free_after * 1e3
            );
            let_go.push((edge, free_after));
        }
        let beside_cliff = let_go
            .iter()
            .any(|(s, f)| (s - best.scale).abs() <= NEAR_CLIFF && (f - best.free_after).abs() > LET_GO_JUMP);
        Ok(Refined {
            rollouts,
            beside_cliff,
            ..best
        })
    }

    /// [`Self::refine`] for a hand whose lateness is not yet read: aimed for
    /// the mean landing over its cycle ([`Self::aim_for_any_let_go`]), or,
    /// where that aim lies past the fastest swing (a cup at the edge of
    /// reach, where the landings over the cycle fall short of the on-time
    /// one), for the on-time hand: the most it can do.
    fn refine_for_any_let_go(
        &mut self,
        imagination: &mut Imagination,
        runner: &Runner,
        first: Swing,
        scale: f64,
        aim: f64,
    ) -> Result<Refined> {
        let on_time = self.rim;
        let known = self.aim_for_any_let_go(imagination, runner, &first)?;
        let refined = match self.refine(
            imagination,
            runner,
            first.clone(),
            scale,
            aim,
            Some(known.clone()),
        ) {
            Err(Error::OutOfReach { .. }) => {
                self.rim = on_time;
                self.refine(imagination, runner, first, scale, aim, Some(known))
            }
            other => other,
        }?;
        Ok(refined.with_more_rollouts(UNKNOWN_LET_GO.len() - 1))
    }

    /// Before any let-go is read, the hand lets go anywhere in the Jaco's
    /// 10 ms cycle, and the landing moves with it: longer while the arm
    /// still gains speed, shorter once it brakes (seed ball: 10 mm longer
    /// 2-6 ms late than on time, 9 mm shorter 9-10 ms late). So `first`
    /// is imagined let go over the cycle ([`UNKNOWN_LET_GO`], the shared
    /// swing once), and the aim moves by how far the mean of those landings
    /// falls from the on-time one: the swing refined for the moved aim
    /// comes down there on time, and on average over the cycle where it
    /// was aimed (its lateness changes the shape of the landings by a
    /// fraction of a millimetre over the scales a refinement goes through).
    /// Returns the on-time rollout of `first`, which the refinement then
    /// need not imagine again. The aim stays where a let-go does not come
    /// down.
    fn aim_for_any_let_go(
        &mut self,
        imagination: &mut Imagination,
        runner: &Runner,
        first: &Swing,
    ) -> Result<Outcome> {
        let lead = finger_lead(self.cfg, self.belief);
        let lates: Vec<f64> = UNKNOWN_LET_GO.iter().map(|(late, _)| *late).collect();
        let mut outcomes = imagination.let_go_at(runner, self.belief, first, lead, self.rim.z, &lates)?;
        let dir = self.axes().0;
        let along = |(_, f): &Outcome| -> Option<f64> {
            let start = f.as_ref()?.start_state()?;
            let (c, _) = self.flight.cross_descending(&start, self.rim.z, self.dt, 3.0)?;
            Some((c.pos - self.rim).dot(&dir))
        };
        let landings: Option<Vec<f64>> = outcomes.iter().map(along).collect();
        if let Some(landings) = landings {
            let mean: f64 = UNKNOWN_LET_GO
                .iter()
                .zip(&landings)
                .map(|((_, w), l)| w * l)
                .sum();
            let shift = mean - landings[0];
            log::debug!(
                "landings over the let-go cycle: {landings:?}, shifting the aim {:.4} m",
                -shift
            );
            self.rim -= dir * shift;
        }
        Ok(outcomes.swap_remove(0))
    }

    /// The swing at `scale` and `aim_offset` from `anchor`'s wind-up, or,
    /// where that would break a limit (a long swing's first rollout can be
    /// centimetres to the side, and turning the base that much further on
    /// the way accelerates it past its limit), the shape's own swing, which
    /// becomes the anchor (its wind-up imagined afresh, once).
    fn swing_near(&self, anchor: &mut Anchor, scale: f64, aim_offset: f64) -> Result<Swing> {
        match self.swing_from(anchor, scale, aim_offset) {
            Err(e @ (Error::Limit { .. } | Error::JointRange { .. })) => {
                log::debug!("a new wind-up for scale {scale:.5} aim {aim_offset:.5}: {e}");
                let swing = self.swing_for(scale, aim_offset)?;
                *anchor = Anchor::of(&swing, aim_offset);
                Ok(swing)
            }
            other => other,
        }
    }

    /// The cup is out of reach: it needs `scale` of the fastest swing.
    fn out_of_reach(&self, scale: f64, aim_offset: f64) -> Error {
        // The release speed is linear in the swing's scale.
        let available = self
            .swing_for(1.0, aim_offset)
            .map(|fastest| nominal_release(&fastest, self.belief).vel.norm())
            .unwrap_or(f64::NAN);
        Error::OutOfReach {
            cup: self.cup,
            needed: scale * available,
            available,
            speed_fraction: self.cfg.speed_fraction,
            short: None,
        }
    }
}

/// A way of planning a throw from what the brain senses and believes.
pub trait ThrowPlanner {
    /// Which planner this is (for reports).
    fn kind(&self) -> Planner;
    /// Plans a throw of the held ball into `cup`.
    fn plan(&mut self, runner: &Runner, cup: usize, belief: &Belief, cfg: &ThrowConfig) -> Result<ThrowPlan>;
    /// Imagines `plan`'s swing let go at other times ([`ThrowPlan::probes`])
    /// for a throw that will be watched; nothing for a planner without a
    /// model to imagine with.
    fn probe_let_go(
        &mut self,
        _runner: &Runner,
        _belief: &Belief,
        _plan: &mut ThrowPlan,
        _cfg: &ThrowConfig,
    ) -> Result<()> {
        Ok(())
    }

    /// The plan is made: lets go of what planning kept for it.
    fn forget(&mut self) {}

    /// A new run (an episode or a game) begins: forgets what the earlier
    /// ones taught it, so that each plays as a fresh planner would (a
    /// sweep reuses one per thread, and a seed must reproduce its run
    /// whichever runs came before).
    fn start_over(&mut self) {}

    /// Which swing kind the throw at `cup` will start from and where the
    /// arm is to wait, wound up, while it plans ([`wind_up_pose`]); no
    /// pose: it plans first and winds up on its way to the swing.
    fn wind_up(
        &self,
        _runner: &Runner,
        _cup: usize,
        _belief: &Belief,
        _cfg: &ThrowConfig,
    ) -> Option<(Option<Joints>, SwingKind)> {
        None
    }
}

/// The flight model refined by rollouts in the brain's imagined world.
#[derive(Debug)]
pub struct ModelPlanner {
    imagination: Imagination,
    priors: AimPriors,
}

impl ModelPlanner {
    /// Loads the brain's own model (on the seed's table) for the rollouts.
    pub fn new(ball: BallKind) -> Result<ModelPlanner> {
        ModelPlanner::on(ball, crate::layout::Table::Seed)
    }

    /// Loads the brain's own model on `table` for the rollouts.
    pub fn on(ball: BallKind, table: crate::layout::Table) -> Result<ModelPlanner> {
        Ok(ModelPlanner {
            imagination: Imagination::new(Twin::for_table(ball, table)?),
            priors: AimPriors::default(),
        })
    }
}

impl ThrowPlanner for ModelPlanner {
    fn kind(&self) -> Planner {
        Planner::Model
    }

    fn plan(&mut self, runner: &Runner, cup: usize, belief: &Belief, cfg: &ThrowConfig) -> Result<ThrowPlan> {
        let plan = plan_throw(runner, &mut self.imagination, cup, belief, cfg, &self.priors)?;
        self.priors.learn(plan.kind, plan.aim_offset);
        Ok(plan)
    }

    fn probe_let_go(
        &mut self,
        runner: &Runner,
        belief: &Belief,
        plan: &mut ThrowPlan,
        cfg: &ThrowConfig,
    ) -> Result<()> {
        plan.probes = late_probes(&mut self.imagination, runner, belief, plan, cfg)?;
        Ok(())
    }

    fn forget(&mut self) {
        self.imagination.forget_wind_up();
    }

    /// The aims the last plans settled on are where the next ones start
    /// their Newton steps: within a run they carry over, into the next
    /// run they would not in a fresh player (game 18 of a seed-table sweep
    /// threw 15 times for the standalone game's 11).
    fn start_over(&mut self) {
        self.imagination.forget_wind_up();
        self.priors = AimPriors::default();
    }

    fn wind_up(
        &self,
        runner: &Runner,
        cup: usize,
        belief: &Belief,
        cfg: &ThrowConfig,
    ) -> Option<(Option<Joints>, SwingKind)> {
        let ball = self.imagination.twin().scene().ball_kind;
        wind_up_pose(runner, ball, cup, belief, cfg, &self.priors)
    }
}

/// The seed report's planner (drag-free projectile, fixed release timer).
#[derive(Debug, Clone, Copy)]
pub struct SeedPlanner {
    pub ball: BallKind,
}

impl ThrowPlanner for SeedPlanner {
    fn kind(&self) -> Planner {
        Planner::Seed
    }

    fn plan(&mut self, runner: &Runner, cup: usize, belief: &Belief, cfg: &ThrowConfig) -> Result<ThrowPlan> {
        plan_throw_seed(runner, self.ball, cup, belief, cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brain::runner::FINGERS_CLOSED;
    use crate::brain::twin::TwinStart;
    use crate::io::{Body, Command, Observation};

    fn believing(late: Option<f64>) -> Belief {
        Belief {
            ball_in_ee: Vector3::zeros(),
            cups: Vec::new(),
            other_ball: None,
            latency_ticks: 0,
            let_go_late: late,
            lift: None,
        }
    }

    #[test]
    fn the_fingers_open_by_what_is_read_less_the_margin() {
        let cfg = ThrowConfig::default();
        // Nothing read yet: the nominal lead (the unknown hand is late by
        // 5 ms on average).
        assert_eq!(finger_lead(&cfg, &believing(None)), cfg.finger_lead);
        // Read on time: the margin later than the nominal lead, so that a
        // hand on time lets go the margin after the release instant.
        let lead = finger_lead(&cfg, &believing(Some(0.0)));
        assert!(
            (lead - (cfg.finger_lead - let_go::MARGIN)).abs() < 1e-12,
            "{lead}"
        );
        let lead = finger_lead(&cfg, &believing(Some(0.006)));
        assert!(
            (lead - cfg.finger_lead - (0.006 - let_go::MARGIN)).abs() < 1e-12,
            "{lead}"
        );
        let on_the_instant = ThrowConfig {
            let_go_margin: 0.0,
            ..ThrowConfig::default()
        };
        let lead = finger_lead(&on_the_instant, &believing(Some(0.006)));
        assert!((lead - cfg.finger_lead - 0.006).abs() < 1e-12, "{lead}");
    }

    /// What the robot knows of `ball`, a belief, and a second twin
    /// standing in for its body: parked, holding the ball where the belief
    /// says.
    fn parked(ball: BallKind) -> Result<(knowledge::Knowledge, Belief, Twin)> {
        let knowledge = knowledge::Knowledge::load(ball)?;
        let belief = Belief {
            ball_in_ee: kinematics::grip_in_ee(),
            cups: knowledge.rack.clone(),
            latency_ticks: 8,
            let_go_late: Some(0.003),
            ..believing(None)
        };
        let mut body = Twin::load(ball)?;
        let parked = Observation {
            q: knowledge::PARK_POSE,
            ..body.observe()
        };
        body.reset(&TwinStart {
            observation: parked,
            ball_in_ee: belief.ball_in_ee,
            other_ball: None,
            last_command: Command::hold(FINGERS_CLOSED),
            latency_ticks: belief.latency_ticks,
            in_flight: Vec::new(),
        })?;
        Ok((knowledge, belief, body))
    }

    /// Runs `f` on [`parked`]'s twin with the fingers closed on the ball,
    /// and an imagination of the same ball to roll swings out in.
    fn holding(
        ball: BallKind,
        f: impl FnOnce(&knowledge::Knowledge, &Belief, &mut Runner, &mut Imagination) -> Result<()>,
    ) -> Result<()> {
        let (knowledge, belief, mut body) = parked(ball)?;
        let mut runner = Runner::new(&mut body, knowledge.limits);
        runner.fingers = FINGERS_CLOSED;
        runner.wait(0.02)?;
        let mut imagination = Imagination::new(Twin::load(ball)?);
        f(&knowledge, &belief, &mut runner, &mut imagination)
    }

    #[test]
    fn a_plan_made_wound_up_keeps_the_wind_up_and_swings_at_once() -> Result<()> {
        holding(BallKind::Seed, |_, belief, runner, imagination| {
            let cfg = ThrowConfig::default();
            let priors = AimPriors::default();
            let ball = BallKind::Seed;
            let (pose, kind) = wind_up_pose(runner, ball, 4, belief, &cfg, &priors).expect("in reach");
            assert_eq!(kind, SwingKind::Arm);
            let pose = pose.expect("the arm's swing winds up before it plans");
            wind_up(runner, pose, None)?;
            let wound_up = runner.sense().time;
            // Held there already: no move, no second hold.
            wind_up(runner, pose, None)?;
            assert_eq!(runner.sense().time, wound_up);
            let plan = plan_throw(runner, imagination, 4, belief, &cfg, &priors)?;
            assert_eq!(
                plan.swing.wind_up, pose,
                "the plan's swings start where the arm waits"
            );
            assert!(plan.predicted_miss < cfg.tolerance, "{plan:?}");
            let released = execute_swing(runner, &plan.swing, None, plan.finger_lead)?;
            let swing = &plan.swing;
            let ticks = swing.to_release() as f64;
            assert!(
                (released - wound_up - ticks * swing.dt).abs() < 1e-9,
                "{released} {wound_up}"
            );
            // The long swing's aim is not known before a plan of its own:
            // it plans first; after one, it winds up for the aim it found.
            let long_only = ThrowConfig {
                arm_swing: false,
                ..cfg.clone()
            };
            let (pose, kind) = wind_up_pose(runner, ball, 4, belief, &long_only, &priors).expect("in reach");
            assert_eq!((pose, kind), (None, SwingKind::Full));
            let learnt = AimPriors {
                full: Some(0.05),
                ..priors
            };
            let (pose, _) = wind_up_pose(runner, ball, 4, belief, &long_only, &learnt).expect("in reach");
            assert!(pose.is_some());
            Ok(())
        })
    }

    #[test]
    fn a_ping_pong_balls_imagined_flight_is_free_by_the_hand_its_drag_is_no_push() -> Result<()> {
        // Its drag (3 m/s² at 5 m/s) is no push: the flight starts
        // milliseconds after the release instant, not near the rims.
        holding(BallKind::Pingpong, |knowledge, belief, runner, imagination| {
            let cfg = ThrowConfig::default();
            let shape = SwingShape::arm(&cfg, &knowledge.limits);
            let dt = runner.period();
            let swing = swing_for(&belief.cups[4], 0.8, 0.0, &shape, &cfg, &knowledge.limits, dt)?;
            let (lead, rim_z) = (finger_lead(&cfg, belief), belief.cups[4].z);
            let (crossing, flight) = imagination.rollout(runner, belief, &swing, lead, rim_z, 0.0)?;
            let flight = flight.expect("the hand lets go");
            assert!(crossing.is_some());
            assert!(
                (0.0..0.02).contains(&flight.let_go_after),
                "free {} s after the release instant",
                flight.let_go_after
            );
            // So its start is by the hand, the release state's neighbour.
            let start = flight.start_state().expect("a path");
            let nominal = nominal_release(&swing, belief);
            assert!(
                (start.pos - nominal.pos).norm() < 0.1,
                "{start:?} against {nominal:?}"
            );
            Ok(())
        })
    }

    #[test]
    fn a_plan_without_the_arms_swing_throws_the_long_one_even_where_the_arm_reaches() -> Result<()> {
        holding(BallKind::Seed, |_, belief, runner, imagination| {
            // The front cup: the arm's swing reaches it.
            let cfg = ThrowConfig::default();
            let arm = plan_throw(runner, imagination, 0, belief, &cfg, &AimPriors::default())?;
            assert_eq!(arm.kind, SwingKind::Arm);
            let long_only = ThrowConfig {
                arm_swing: false,
                ..cfg
            };
            let long = plan_throw(runner, imagination, 0, belief, &long_only, &AimPriors::default())?;
            assert_eq!(long.kind, SwingKind::Full);
            assert!(long.predicted_miss < long_only.tolerance, "{long:?}");
            Ok(())
        })
    }

    /// A seed-ball swing at the middle cup, and where a ball lies on the
    /// table well beside it and just beside its path.
    fn swing_and_balls(
        k: &knowledge::Knowledge,
        belief: &Belief,
        dt: f64,
    ) -> Result<(Swing, [Vector3<f64>; 2])> {
        let cfg = ThrowConfig::default();
        let shape = SwingShape::arm(&cfg, &k.limits);
        let swing = swing_for(&belief.cups[4], 0.9, 0.0, &shape, &cfg, &k.limits, dt)?;
        let r = BallKind::Seed.radius();
        let on_table = |x: f64, y: f64| Vector3::new(x, y, k.table_top_z + r);
        let far = on_table(0.3, -0.35);
        // Near: the first spot on a 1 cm grid that the swing itself passes
        // 2 cm or more off, and its stretch within the margin.
        let passes = |p: &Vector3<f64>| {
            crate::brain::clearance::closest_approach(&swing.wind_up, &swing.follow_through_end(), p) - r
        };
        let near = (0..80)
            .flat_map(|i| (0..80).map(move |j| (i, j)))
            .map(|(i, j)| on_table(0.01 * i as f64, -0.4 + 0.01 * j as f64))
            .find(|p| passes(p) > 0.02 && crate::brain::rollout::swing_may_touch(&swing, *p, r))
            .expect("a spot beside the path");
        assert!(!crate::brain::rollout::swing_may_touch(&swing, far, r));
        assert!(crate::brain::rollout::swing_may_touch(&swing, near, r));
        Ok((swing, [far, near]))
    }

    #[test]
    fn a_resting_ball_the_swing_passes_changes_nothing_imagined_but_the_cost() -> Result<()> {
        // Two twins swing the same swing, one with a ball resting on the
        // table well beside the arm's path, one with it out of reach: the
        // held ball's flight is the same but for the solver's rounding.
        let (knowledge, belief, _) = parked(BallKind::Seed)?;
        let (swing, [far, _]) = swing_and_balls(&knowledge, &belief, 1e-3)?;
        let flown = |other_ball: Option<Vector3<f64>>| -> Result<Vector3<f64>> {
            let (_, _, mut body) = parked(BallKind::Seed)?;
            let start = TwinStart {
                observation: Observation {
                    q: knowledge::PARK_POSE,
                    ..body.observe()
                },
                ball_in_ee: belief.ball_in_ee,
                other_ball,
                last_command: Command::hold(FINGERS_CLOSED),
                latency_ticks: belief.latency_ticks,
                in_flight: Vec::new(),
            };
            body.reset(&start)?;
            let mut runner = Runner::new(&mut body, knowledge.limits);
            runner.fingers = FINGERS_CLOSED;
            execute_swing(
                &mut runner,
                &swing,
                None,
                finger_lead(&ThrowConfig::default(), &belief),
            )?;
            runner.wait(0.1)?;
            drop(runner);
            Ok(body.ball_position())
        };
        let (with, without) = (flown(Some(far))?, flown(None)?);
        assert!((with - without).norm() < 1e-9, "{with} against {without}");
        assert!(with.z > knowledge.table_top_z + 0.2, "the ball flies: {with}");
        Ok(())
    }

    #[test]
    fn rollouts_leave_out_a_ball_no_swing_can_touch_and_imagine_one_beside_the_path() -> Result<()> {
        holding(BallKind::Seed, |knowledge, belief, runner, imagination| {
            let (swing, [far, near]) = swing_and_balls(knowledge, belief, runner.period())?;
            wind_up(runner, swing.wind_up, None)?;
            let (lead, rim_z) = (finger_lead(&ThrowConfig::default(), belief), belief.cups[4].z);
            let mut roll = |other_ball| {
                let believing = Belief {
                    other_ball,
                    ..belief.clone()
                };
                imagination.rollout(runner, &believing, &swing, lead, rim_z, 0.0)
            };
            let alone = roll(None)?;
            assert_eq!(roll(Some(far))?, alone, "left out: bit for bit");
            let beside = roll(Some(near))?;
            assert_ne!(beside, alone, "imagined: the solver's rounding differs");
            let (a, b) = (alone.0.expect("crosses"), beside.0.expect("crosses"));
            assert!((a - b).norm() < 1e-6, "{a} against {b}");
            Ok(())
        })
    }

    #[test]
    fn the_newton_steps_stop_after_rollouts_that_find_nothing_better() {
        assert!(!stalled(&[]));
        assert!(!stalled(&[0.02, 0.03]), "one better rollout before is needed");
        assert!(!stalled(&[0.025, 0.0045, 0.0034, 0.0025]), "converging");
        assert!(
            !stalled(&[0.025, 0.0045, 0.0034, 0.0025, 0.0044]),
            "one worse only"
        );
        assert!(stalled(&[0.025, 0.0045, 0.0034, 0.0025, 0.0044, 0.0046]));
        assert!(
            !stalled(&[0.025, 0.0045, 0.0034, 0.0025, 0.0044, 0.0024]),
            "a better one"
        );
    }

    #[test]
    fn the_let_go_is_checked_a_cliffs_width_either_side_unless_a_rollout_went_as_far() {
        // No rollout beside the best: both edges.
        assert_eq!(
            cliff_edges(0.9, &[(0.9, 0.008)]),
            vec![0.9 + NEAR_CLIFF, 0.9 - NEAR_CLIFF]
        );
        // One went as far below: the upper edge only.
        assert_eq!(
            cliff_edges(0.9, &[(0.885, 0.008), (0.9, 0.008)]),
            vec![0.9 + NEAR_CLIFF]
        );
        // Near the fastest swing, the upper edge is the fastest.
        assert_eq!(cliff_edges(0.995, &[(0.98, 0.008), (0.995, 0.008)]), vec![1.0]);
        // At the fastest, only below.
        assert_eq!(cliff_edges(1.0, &[(1.0, 0.008)]), vec![1.0 - NEAR_CLIFF]);
    }

    #[test]
    fn rollouts_from_the_kept_wind_up_are_the_replays_they_replace() -> Result<()> {
        holding(BallKind::Seed, |knowledge, belief, runner, imagination| {
            let cfg = ThrowConfig::default();
            let shape = SwingShape::arm(&cfg, &knowledge.limits);
            let swing = swing_for(
                &belief.cups[4],
                0.9,
                0.0,
                &shape,
                &cfg,
                &knowledge.limits,
                runner.period(),
            )?;
            let (lead, rim_z) = (finger_lead(&cfg, belief), belief.cups[4].z);
            let (_, imagined) = imagination.rollout(runner, belief, &swing, lead, rim_z, 0.0)?;
            let plan = ThrowPlan {
                cup: 4,
                kind: shape.kind,
                swing: swing.clone(),
                scale: 0.9,
                aim_offset: 0.0,
                release_pos: Vector3::zeros(),
                release_vel: Vector3::zeros(),
                aim_point: belief.cups[4],
                predicted_miss: 0.0,
                rollouts: 1,
                imagined,
                finger_lead: finger_lead(&cfg, belief),
                probes: Vec::new(),
                beside_cliff: false,
            };
            let probes = late_probes(imagination, runner, belief, &plan, &cfg)?;
            assert_eq!(probes.len(), 1 + let_go::PROBES.len());
            for (probe, late) in probes[1..].iter().zip(let_go::PROBES) {
                // A fresh imagination replays the wind-up.
                let mut fresh = Imagination::new(Twin::load(BallKind::Seed)?);
                let (_, replayed) = fresh.rollout(runner, belief, &swing, lead, rim_z, late)?;
                let replayed = replayed.expect("the replayed probe flies");
                // Bit for bit: the snapshot is the state the replay reaches.
                assert_eq!(probe.late, late);
                assert_eq!(probe.after, replayed.let_go_after, "late {late}");
                assert_eq!(Some(probe.start), replayed.start_state(), "late {late}");
            }
            // And the lateness reached the imagined hand: the later probes fly
            // free later (the early one is pushed by the opening fingers).
            let afters: Vec<f64> = probes.iter().map(|p| p.after).collect();
            assert!(afters[2] < afters[3] && afters[3] < afters[4], "{afters:?}");
            // A hand that lets go before the release instant: the shared
            // part ends ticks before it, and still nothing differs.
            let lates = [-0.03, -0.02];
            let outcomes = imagination.let_go_at(runner, belief, &swing, lead, rim_z, &lates)?;
            for (outcome, late) in outcomes.into_iter().zip(lates) {
                let mut fresh = Imagination::new(Twin::load(BallKind::Seed)?);
                let replayed = fresh.rollout(runner, belief, &swing, lead, rim_z, late)?;
                assert_eq!(outcome, replayed, "late {late}");
            }
            Ok(())
        })
    }
}
