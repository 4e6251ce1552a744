//! The arm's limits as the robot's own model declares them: joint speeds,
//! accelerations, torques and ranges, and the fingers' range.

use crate::error::{Error, LimitKind, Result};
use crate::io::Joints;
use crate::mujoco::Model;
use crate::plant::SceneIds;

/// The arm's limits, as the model declares them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Limits {
    /// Joint speed limits (rad/s): the velocity actuators' ctrlrange.
    pub speed: Joints,
    /// Joint acceleration limits (rad/s²): `<numeric name="ur3_accel_limit">`.
    pub accel: Joints,
    /// Joint torque limits (N m): the actuators' forcerange.
    pub torque: Joints,
    /// Joint position range (rad).
    pub position: [(f64, f64); 6],
    /// Finger angle range (rad): open (negative) to closed.
    pub finger: (f64, f64),
}

impl Limits {
    /// Whether joint `i` (0-based) may move at `|v|` (rad/s), or accelerate
    /// at `|v|` (rad/s²); the error names the joint, the value and the limit.
    /// NaN breaks every limit.
    pub fn check(&self, i: usize, kind: LimitKind, v: f64) -> Result<()> {
        let limit = match kind {
            LimitKind::Speed => self.speed[i],
            LimitKind::Acceleration => self.accel[i],
        };
        if v.abs() <= limit {
            Ok(())
        } else {
            Err(Error::Limit {
                joint: i + 1,
                kind,
                value: v,
                limit,
            })
        }
    }

    /// Whether angle `q` lies in joint `i`'s range (0-based); the error names both.
    pub fn check_position(&self, i: usize, q: f64) -> Result<()> {
        let (lo, hi) = self.position[i];
        if (lo..=hi).contains(&q) {
            Ok(())
        } else {
            Err(Error::JointRange {
                joint: i + 1,
                value: q,
                lo,
                hi,
            })
        }
    }

    /// These limits with every speed and acceleration limit scaled by
    /// `fraction` (what a move that leaves the rest as headroom may use).
    pub fn scaled(&self, fraction: f64) -> Limits {
        Limits {
            speed: self.speed.map(|v| v * fraction),
            accel: self.accel.map(|a| a * fraction),
            ..*self
        }
    }

    pub fn from_model(m: &Model, ids: &SceneIds) -> Result<Limits> {
        let missing = |what: &str, i: usize| Error::ModelMismatch {
            what: format!("arm joint {} has no {what}", i + 1),
        };
        let mut speed = [0.0; 6];
        let mut torque = [0.0; 6];
        let mut position = [(0.0, 0.0); 6];
        for i in 0..6 {
            let a = ids.arm_actuators[i];
            if !m.actuator_is_velocity_servo(a) {
                return Err(missing("velocity servo", i));
            }
            speed[i] = m.actuator_ctrl_range(a).ok_or_else(|| missing("ctrlrange", i))?.1;
            torque[i] = m
                .actuator_force_range(a)
                .ok_or_else(|| missing("forcerange", i))?
                .1;
            position[i] = m
                .joint_range(ids.arm_joints[i])
                .ok_or_else(|| missing("range", i))?;
        }
        let acc = m.numeric("ur3_accel_limit")?;
        if acc.len() != 6 {
            return Err(Error::ModelMismatch {
                what: format!("ur3_accel_limit holds {} numbers, not 6", acc.len()),
            });
        }
        let finger = m
            .actuator_ctrl_range(ids.finger_actuators[0])
            .unwrap_or((-0.45, 0.9));
        Ok(Limits {
            speed,
            accel: std::array::from_fn(|i| acc[i]),
            torque,
            position,
            finger,
        })
    }
}
