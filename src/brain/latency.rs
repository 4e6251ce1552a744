//! Measuring the command latency: from rest, a short velocity step on
//! wrist 3 is sent and the ticks counted until its encoder shows the joint
//! moving. The same test in the brain's own model (which has no latency)
//! gives the servo's own response time; the difference is the latency.
//! The UR controller's loop takes 2–8 ms (125–500 Hz) and its value is not
//! on any datasheet, so the robot measures it rather than assumes it.

use crate::brain::runner::Runner;
use crate::brain::twin::{Twin, TwinStart};
use crate::error::Result;
use crate::io::Command;

/// The step (rad/s): a tenth of wrist 3's speed limit, a small turn of the hand.
const STEP: f64 = 0.6;
/// Wrist 3 counts as moving above this speed (rad/s): well above the
/// encoders' velocity noise (σ 0.007 rad/s in the realistic world).
const MOVING: f64 = 0.1;
/// Longest wait for the joint to move (ticks).
const MAX_TICKS: usize = 60;

/// Ticks from the step's first command to the first reading above
/// `MOVING`; `None` if the joint did not move within `MAX_TICKS`. Leaves
/// the arm to the runner's hold position again.
pub fn step_response_ticks(runner: &mut Runner) -> Result<Option<usize>> {
    let fingers = runner.fingers;
    let mut velocity = [0.0; 6];
    velocity[5] = STEP;
    let step = Command {
        arm_velocity: velocity,
        fingers,
    };
    let mut moved = None;
    for k in 1..=MAX_TICKS {
        runner.send(&step)?;
        if runner.sense().qd[5].abs() > MOVING {
            moved = Some(k);
            break;
        }
    }
    runner.send(&Command::hold(fingers))?;
    runner.wait(0.1)?;
    Ok(moved)
}

/// The latency (ticks): the body's response less the model's.
pub fn latency_ticks(body: Option<usize>, model: Option<usize>) -> usize {
    match (body, model) {
        (Some(b), Some(m)) => b.saturating_sub(m),
        _ => 0,
    }
}

/// The command latency (ticks) of the runner's body: its step response
/// against that of the brain's own model `twin`, started from the same state.
pub fn measure(runner: &mut Runner, twin: &mut Twin) -> Result<usize> {
    twin.reset(&TwinStart {
        observation: runner.sense(),
        // The model holds its ball at the grip point (the world's lies on the
        // table): on wrist 3's axis, it hardly changes the step response.
        ball_in_ee: crate::brain::kinematics::grip_in_ee(),
        other_ball: None,
        last_command: runner.last_command(),
        latency_ticks: 0,
        in_flight: Vec::new(),
    })?;
    let model = {
        let mut r = Runner::new(twin, runner.limits);
        r.fingers = runner.fingers;
        step_response_ticks(&mut r)?
    };
    let body = step_response_ticks(runner)?;
    Ok(latency_ticks(body, model))
}
