//! Picking a ball up, using only what the robot senses: the overhead
//! camera (detector, with the camera as calibrated) and its joint encoders.

use crate::brain::clearance;
use crate::brain::control::Blend;
use crate::brain::kinematics::{self, Joints};
use crate::brain::knowledge::{Knowledge, PARK_POSE};
use crate::brain::limits::Limits;
use crate::brain::perception::{self, CameraFrame, Snapshot};
use crate::brain::runner::{FINGERS_OPEN, Runner};
use crate::brain::timeline::Phase;
use crate::brain::vision::DetectorConfig;
use crate::error::{Error, Result};
use crate::plant::gripper::{finger_angle_with_gap, finger_contact_angle};
use nalgebra::Vector3;
use std::time::Instant;

/// Parameters of a pick.
#[derive(Debug, Clone)]
pub struct PickConfig {
    /// Overhead image size for detection.
    pub camera_size: (u32, u32),
    pub detector: DetectorConfig,
    /// Height of the grip point above the ball centre before descending (m).
    pub approach_height: f64,
    /// Lift after grasping (m).
    pub lift_height: f64,
    /// Fraction of the speed and acceleration limits the moves use.
    pub speed_fraction: f64,
    /// Simulated time to hold the lifted ball before judging the grasp (s).
    pub hold_time: f64,
    /// Finger set-point ramp while closing (rad/s).
    pub finger_close_rate: f64,
    /// A finger lagging its set-point by this much (rad) touches the ball.
    pub finger_stall_lag: f64,
    /// Fingers stop this far (rad) short of touching the ball.
    pub finger_clearance: f64,
    /// While the arm settles over the ball the fingers close, unwatched,
    /// until this far (m) from it; the watched close goes on from there.
    pub ready_finger_gap: f64,
}

impl Default for PickConfig {
    fn default() -> Self {
        PickConfig {
            camera_size: (640, 480),
            detector: DetectorConfig::default(),
            approach_height: 0.10,
            lift_height: 0.08,
            // 10 % of the speed limits left to the feedback of the
            // position loop.
            speed_fraction: 0.9,
            hold_time: 1.0,
            finger_close_rate: 1.0,
            finger_stall_lag: 0.03,
            finger_clearance: 0.02,
            // Of the 9 mm (seed ball) and 14 mm (ping-pong) the open fingers
            // leave: the watched close is 0.17 and 0.14 rad, not 0.40 and 0.56.
            ready_finger_gap: 0.005,
        }
    }
}

/// The arm holds still this long over the ball before the fingers close
/// (s): the descent's last tracking error settles. (0.05 s was tried: in
/// game sweeps about one pick in 40 then failed to hold the ball.)
pub const SETTLE_BEFORE_CLOSING: f64 = 0.2;

/// The descent onto the ball uses this share of the moves' speed fraction.
pub const DESCENT_SHARE: f64 = 0.5;

/// Below this height over the grasp (m) the hand keeps to the descent's
/// own line: the fingertips, 27.5 mm beyond the grip point, come down past
/// the seed ball's top there.
pub const LOW_OVER_GRASP: f64 = 0.06;

/// How much further aside (m) from the grasp point than the descent alone
/// the hand may be below [`LOW_OVER_GRASP`]: well inside the 8 mm the open
/// fingers leave around the ball's widest part on the way down.
pub const ASIDE_TOLERANCE: f64 = 0.002;

/// What the brain decided to grasp.
#[derive(Debug, Clone, Copy)]
pub struct PickPlan {
    pub target: Vector3<f64>,
    pub approach: Joints,
    pub grasp: Joints,
    pub lift: Joints,
}

/// Brain: the nearest detected ball the hand can take from above, and the
/// joint targets to pick it. Balls out of reach (one at the far end of
/// the table, say) are passed over, not reached for.
pub fn plan_pick(detected: &[Vector3<f64>], cfg: &PickConfig) -> Result<PickPlan> {
    let mut by_distance: Vec<&Vector3<f64>> = detected.iter().collect();
    by_distance.sort_by(|a, b| a.xy().norm().total_cmp(&b.xy().norm()));
    let nearest = by_distance.first().ok_or(Error::NoBallDetected)?;
    by_distance
        .iter()
        .find_map(|&&target| pick_at(target, cfg).ok())
        .ok_or_else(|| Error::NoBallInReach {
            seen: detected.len(),
            nearest_m: nearest.xy().norm(),
        })
}

/// The approach, grasp and lift poses over a ball at `target`.
fn pick_at(target: Vector3<f64>, cfg: &PickConfig) -> Result<PickPlan> {
    let up = |h: f64| target + Vector3::new(0.0, 0.0, h);
    Ok(PickPlan {
        target,
        approach: kinematics::topdown_ik(&up(cfg.approach_height))?,
        grasp: kinematics::topdown_ik(&target)?,
        lift: kinematics::topdown_ik(&up(cfg.lift_height))?,
    })
}

/// An overhead image of `size`, before the brain knows its camera.
pub fn snapshot(runner: &mut Runner, size: (u32, u32)) -> Result<Snapshot> {
    let t = Instant::now();
    let image = runner.capture(size.0, size.1)?;
    Ok(Snapshot {
        image,
        render_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

/// From the balls `detected` in an image taken with the arm out of view
/// ([`balls_seen`]): plans, reaches the nearest ball (from where the arm
/// stands, or by the parking pose) and closes the fingers around it.
/// Returns the plan and the other balls seen.
pub fn reach_and_close(
    runner: &mut Runner,
    detected: Vec<Vector3<f64>>,
    knowledge: &Knowledge,
    cfg: &PickConfig,
) -> Result<(PickPlan, Vec<Vector3<f64>>)> {
    let plan = plan_pick(&detected, cfg)?;
    // Act: by the parking pose where the straight way over the ball would
    // take the arm lower than it will be there.
    if runner.hold != PARK_POSE
        && !clearance::stays_above(&runner.hold, &plan.approach, knowledge.table_top_z)
    {
        runner.enter(Phase::Park);
        runner.move_to(PARK_POSE, cfg.speed_fraction)?;
    }
    runner.enter(Phase::Reach);
    runner.fingers = FINGERS_OPEN;
    // Over the ball, and down onto it as the move there ends.
    let reach = reach_blend(runner.hold, &plan, &runner.limits, cfg, runner.period())?;
    runner.follow_blend(&reach, Phase::Reach)?;
    runner.enter(Phase::Grasp);
    let ready = finger_angle_with_gap(knowledge.ball.radius(), cfg.ready_finger_gap);
    settle_with_fingers_at(runner, ready)?;
    close_until_contact(runner, knowledge.ball.radius(), cfg)?;
    let others = detected
        .into_iter()
        .filter(|p| (p - plan.target).norm() > 1e-9)
        .collect();
    Ok((plan, others))
}

/// The balls seen on the table top in `frame` (beyond the table it was
/// told it stands at is floor).
pub fn balls_seen(frame: &CameraFrame, knowledge: &Knowledge, cfg: &PickConfig) -> Vec<Vector3<f64>> {
    let table = knowledge.layout.table.spec();
    let half = 0.5 * table.width;
    let detector = DetectorConfig {
        table_top: Some([table.near_end, table.far_end(), -half, half]),
        ..cfg.detector.clone()
    };
    let dets = perception::locate(frame, knowledge.ball, knowledge.table_top_z, &detector);
    dets.balls.iter().map(|d| Vector3::from(d.position)).collect()
}

/// Whether the balls seen in one look are those seen a moment before,
/// each within `tolerance` (m) of where it was: none came, went or rolled.
pub fn balls_still(before: &[Vector3<f64>], now: &[Vector3<f64>], tolerance: f64) -> bool {
    before.len() == now.len()
        && now
            .iter()
            .all(|b| before.iter().any(|a| (a - b).xy().norm() <= tolerance))
}

/// The reach from `start` over the ball and down onto it (`plan`): the
/// descent starts as soon as the move over the ball lets it within the
/// limits ([`Blend::fastest`]), or later, 5 ms at a time, until the hand
/// keeps to the descent's line ([`keeps_to_descent`]). From the parking
/// pose it starts at once; from farther (where the calibration leaves the
/// arm) the longer move's deceleration would carry the hand aside on the
/// way down.
pub fn reach_blend(
    start: Joints,
    plan: &PickPlan,
    limits: &Limits,
    cfg: &PickConfig,
    dt: f64,
) -> Result<Blend> {
    let fractions = (cfg.speed_fraction, cfg.speed_fraction * DESCENT_SHARE);
    let mut blend = Blend::fastest(start, plan.approach, plan.grasp, limits, fractions, dt)?;
    let scaled = limits.scaled(cfg.speed_fraction);
    let later = (0.005 / dt).round().max(1.0) * dt;
    // One move after the other (the second starting as the first ends)
    // keeps to the line and the limits.
    while blend.second_starts < blend.first.duration
        && !(blend.within(&scaled) && keeps_to_descent(&blend, dt))
    {
        blend.second_starts = (blend.second_starts + later).min(blend.first.duration);
    }
    Ok(blend)
}

/// Whether, below [`LOW_OVER_GRASP`] over the grasp, `blend`'s hand is at
/// most [`ASIDE_TOLERANCE`] further aside from the grasp point than the
/// descent (its second move) alone takes it; sampled every `dt`.
pub fn keeps_to_descent(blend: &Blend, dt: f64) -> bool {
    let grasped = kinematics::grip_position(&blend.second.goal);
    let aside_low = |q: Joints| {
        let p = kinematics::grip_position(&q) - grasped;
        if p.z < LOW_OVER_GRASP { p.xy().norm() } else { 0.0 }
    };
    let samples =
        |duration: f64| (0..=(duration / dt).ceil() as usize).map(move |k| (k as f64 * dt).min(duration));
    let alone = samples(blend.second.duration)
        .map(|t| aside_low(blend.second.sample(t).0))
        .fold(0.0, f64::max);
    samples(blend.duration()).all(|t| aside_low(blend.sample(t).0) <= alone + ASIDE_TOLERANCE)
}

/// Holds the arm still for [`SETTLE_BEFORE_CLOSING`] while the finger
/// set-points ramp to `ready` at [`READY_RATE`] (a step would make the
/// lightly damped fingers overshoot into the ball), and on until every
/// finger has read within [`READY_TOLERANCE`] of it for [`READY_STEADY`]
/// (at most [`READY_WAIT_MAX`] in all): the watched close must start with
/// the fingers at rest, or their ringing would read as a touch.
fn settle_with_fingers_at(runner: &mut Runner, ready: f64) -> Result<()> {
    let dt = runner.period();
    let q = runner.hold;
    let (mut waited, mut steady) = (0.0, 0.0);
    while waited < SETTLE_BEFORE_CLOSING - 1e-9 || (waited < READY_WAIT_MAX && steady < READY_STEADY - 1e-9) {
        for f in runner.fingers.iter_mut() {
            *f = if *f < ready {
                (*f + READY_RATE * dt).min(ready)
            } else {
                ready
            };
        }
        runner.tick(&q, &[0.0; 6])?;
        waited += dt;
        let near = runner
            .sense()
            .fingers
            .iter()
            .all(|f| (f - ready).abs() <= READY_TOLERANCE);
        steady = if near { steady + dt } else { 0.0 };
    }
    Ok(())
}

/// How fast (rad/s) the finger set-points ramp to their ready angle, how
/// near (rad; five times the encoders' noise) and how long (s) the
/// fingers must read to it, and how long (s) the settle waits for them at
/// most.
const READY_RATE: f64 = 6.0;
const READY_TOLERANCE: f64 = 0.01;
const READY_STEADY: f64 = 0.03;
const READY_WAIT_MAX: f64 = 0.5;

/// Closes the fingers gently around a ball of known size: the set-points
/// ramp to just short of the angle at which each finger would touch the
/// ball (stopping early where a finger stalls against it). Squeezing would
/// push a light ball along the tilted fingers, off the grip point, and the
/// weld would then hold it off-centre, which spoils the throw.
pub fn close_until_contact(runner: &mut Runner, radius: f64, cfg: &PickConfig) -> Result<()> {
    let dt = runner.period();
    let contact = finger_contact_angle(radius) - cfg.finger_clearance;
    let mut stalled = [false; 3];
    for _ in 0..(1.5 / dt) as usize {
        let s = runner.sense();
        // The set-points the fingers can have answered by now: those of a
        // measured latency ago (a finger is not stalled merely because the
        // latest set-points have not reached it yet).
        let answered = runner
            .recent_commands(runner.latency_ticks + 1)
            .first()
            .map_or(runner.fingers, |c| c.fingers);
        for (i, done) in stalled.iter_mut().enumerate() {
            if *done {
                continue;
            }
            let lagging = answered[i] - s.fingers[i] > cfg.finger_stall_lag;
            let set = &mut runner.fingers[i];
            let arrived = *set >= contact && (s.fingers[i] - contact).abs() < 0.005;
            if lagging || arrived {
                *done = true;
            } else {
                *set = (*set + cfg.finger_close_rate * dt).min(contact);
            }
        }
        if stalled.iter().all(|s| *s) {
            break;
        }
        let q = runner.hold;
        runner.tick(&q, &[0.0; 6])?;
    }
    Ok(())
}

/// Lifts the closed hand (the world's hand holds whatever its fingers
/// closed around; the robot does not know whether it did).
pub fn lift(runner: &mut Runner, plan: &PickPlan, cfg: &PickConfig) -> Result<()> {
    runner.enter(Phase::Lift);
    runner.move_to(plan.lift, cfg.speed_fraction)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Still: the same balls, each within the tolerance, in any order.
    /// Not still: one rolled, one came or went.
    #[test]
    fn balls_are_still_when_none_came_went_or_rolled() {
        let (a, b) = (Vector3::new(0.3, -0.1, 0.78), Vector3::new(0.35, 0.12, 0.78));
        let nudged = a + Vector3::new(0.002, -0.001, 0.0);
        assert!(balls_still(&[a, b], &[b, nudged], 0.003));
        assert!(!balls_still(
            &[a, b],
            &[b, a + Vector3::new(0.004, 0.0, 0.0)],
            0.003
        ));
        assert!(!balls_still(&[a, b], &[b], 0.003));
        assert!(!balls_still(&[a], &[a, b], 0.003));
        assert!(balls_still(&[], &[], 0.003));
    }

    const FAR_END: Vector3<f64> = Vector3::new(2.112, 0.163, 0.025);
    const NEAR: Vector3<f64> = Vector3::new(0.33, 0.01, 0.025);

    #[test]
    fn a_ball_out_of_reach_is_passed_over_for_one_in_reach() {
        let cfg = PickConfig::default();
        // The far ball is listed first and a nearer one (inside the wrist
        // offset, right at the base) cannot be taken either.
        let at_base = Vector3::new(0.02, 0.0, 0.025);
        let plan = plan_pick(&[FAR_END, at_base, NEAR], &cfg).unwrap();
        assert_eq!(plan.target, NEAR);
    }

    #[test]
    fn only_balls_out_of_reach_is_its_own_error() {
        let err = plan_pick(&[FAR_END], &PickConfig::default()).unwrap_err();
        match err {
            Error::NoBallInReach { seen: 1, nearest_m } => {
                assert!((nearest_m - FAR_END.xy().norm()).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            plan_pick(&[], &PickConfig::default()),
            Err(Error::NoBallDetected)
        ));
    }
}
