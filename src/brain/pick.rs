//! Picking a ball up, using only what the robot senses: the overhead
//! camera (detector, with the camera as calibrated) and its joint encoders.

use crate::brain::kinematics::{self, Joints};
use crate::brain::knowledge::Knowledge;
use crate::brain::perception::{self, CameraFrame};
use crate::brain::runner::{FINGERS_OPEN, Runner};
use crate::brain::timeline::Phase;
use crate::brain::vision::{DetectorConfig, PinholeCamera};
use crate::error::{Error, Result};
use crate::plant::gripper::finger_contact_angle;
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
        }
    }
}

/// The arm holds still this long over the ball before the fingers close
/// (s): the descent's last tracking error settles. (0.05 s was tried: in
/// game sweeps about one pick in 40 then failed to hold the ball.)
pub const SETTLE_BEFORE_CLOSING: f64 = 0.2;

/// The descent onto the ball uses this share of the moves' speed fraction.
pub const DESCENT_SHARE: f64 = 0.5;

/// What the brain decided to grasp.
#[derive(Debug, Clone, Copy)]
pub struct PickPlan {
    pub target: Vector3<f64>,
    pub approach: Joints,
    pub grasp: Joints,
    pub lift: Joints,
}

/// Brain: the nearest detected ball and the joint targets to pick it.
pub fn plan_pick(detected: &[Vector3<f64>], cfg: &PickConfig) -> Result<PickPlan> {
    let target = *detected
        .iter()
        .min_by(|a, b| a.xy().norm().total_cmp(&b.xy().norm()))
        .ok_or(Error::NoBallDetected)?;
    let up = |h: f64| target + Vector3::new(0.0, 0.0, h);
    let approach = kinematics::topdown_ik(&up(cfg.approach_height))?;
    let grasp = kinematics::topdown_ik(&target)?;
    let lift = kinematics::topdown_ik(&up(cfg.lift_height))?;
    Ok(PickPlan {
        target,
        approach,
        grasp,
        lift,
    })
}

/// An overhead image with the camera as the brain knows it.
pub fn look(runner: &mut Runner, camera: &PinholeCamera) -> Result<CameraFrame> {
    let t = Instant::now();
    let image = runner.capture(camera.width, camera.height)?;
    Ok(CameraFrame {
        image,
        camera: camera.clone(),
        render_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

/// From an image taken with the arm parked out of view: plans, reaches the
/// nearest ball and closes the fingers around it. Returns the plan and the
/// other balls seen.
pub fn reach_and_close(
    runner: &mut Runner,
    frame: &CameraFrame,
    knowledge: &Knowledge,
    cfg: &PickConfig,
) -> Result<(PickPlan, Vec<Vector3<f64>>)> {
    let dets = perception::locate(frame, knowledge.ball, knowledge.table_top_z, &cfg.detector);
    let detected: Vec<Vector3<f64>> = dets.balls.iter().map(|d| Vector3::from(d.position)).collect();
    let plan = plan_pick(&detected, cfg)?;
    // Act.
    runner.enter(Phase::Reach);
    runner.fingers = FINGERS_OPEN;
    runner.move_to(plan.approach, cfg.speed_fraction)?;
    runner.move_to(plan.grasp, cfg.speed_fraction * DESCENT_SHARE)?;
    runner.enter(Phase::Grasp);
    runner.wait(SETTLE_BEFORE_CLOSING)?;
    close_until_contact(runner, knowledge.ball.radius(), cfg)?;
    let others = detected
        .into_iter()
        .filter(|p| (p - plan.target).norm() > 1e-9)
        .collect();
    Ok((plan, others))
}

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
