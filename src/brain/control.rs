//! Joint-space trajectories within the arm's limits (time-optimal along a
//! straight line in joint space), and the servo loop
//! that tracks them through the velocity actuators.

use crate::brain::kinematics::Joints;
use crate::brain::limits::Limits;
use crate::error::{Error, LimitKind, Result};

/// A rest-to-rest move along the straight line in joint space, with a
/// trapezoidal speed profile along it: constant acceleration for
/// `accel_time`, cruise, constant deceleration for `accel_time` (no
/// cruise when `accel_time` is half the duration). Every joint follows the
/// same normalised profile, so all start and finish together.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub start: Joints,
    pub goal: Joints,
    pub duration: f64,
    /// Time spent accelerating (and as long decelerating), s.
    pub accel_time: f64,
}

/// How far each joint moves, and the joint whose speed and whose
/// acceleration limit bind a move along the line (the smallest limit per
/// radian of travel): `(distances, (Vmax, joint), (Amax, joint))` with the
/// normalised limits V = v/d and A = a/d (1/s, 1/s²).
fn line_limits(start: &Joints, goal: &Joints, limits: &Limits) -> (Joints, (f64, usize), (f64, usize)) {
    let d: Joints = std::array::from_fn(|i| (goal[i] - start[i]).abs());
    let tightest = |lim: &Joints| {
        (0..6)
            .filter(|&i| d[i] > 0.0)
            .map(|i| (lim[i] / d[i], i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((f64::INFINITY, 0))
    };
    (d, tightest(&limits.speed), tightest(&limits.accel))
}

impl Trajectory {
    /// The fastest move along the line whose speeds and accelerations stay
    /// within `fraction` (0, 1] of every joint's limits: at the binding
    /// joint's acceleration limit, cruising at the binding speed limit if
    /// the move is long enough to reach it (time-optimal for the line).
    pub fn fastest(start: Joints, goal: Joints, limits: &Limits, fraction: f64) -> Result<Trajectory> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(Error::InvalidArgument {
                name: "speed fraction",
                value: fraction.to_string(),
                expected: "0 < fraction <= 1",
            });
        }
        let scaled = limits.scaled(fraction);
        let (_, (v, _), (a, _)) = line_limits(&start, &goal, &scaled);
        let duration = if !v.is_finite() {
            0.0
        } else if v * v >= a {
            // Never reaches the speed limit: accelerate half-way.
            2.0 / a.sqrt()
        } else {
            1.0 / v + v / a
        };
        // Round up to whole milliseconds so the move ends on a step.
        Trajectory::new(start, goal, (duration * 1e3).ceil().max(1.0) / 1e3, &scaled)
    }

    /// A move of a given duration, with the least acceleration that keeps
    /// every joint within its speed limit; refused (not slowed down) if it
    /// would exceed a speed, acceleration or position limit.
    pub fn new(start: Joints, goal: Joints, duration: f64, limits: &Limits) -> Result<Trajectory> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(Error::InvalidArgument {
                name: "trajectory duration",
                value: duration.to_string(),
                expected: "a finite number of seconds > 0",
            });
        }
        for i in 0..6 {
            limits.check_position(i, start[i])?;
            limits.check_position(i, goal[i])?;
        }
        let (d, (v_max, vj), (a_max, aj)) = line_limits(&start, &goal, limits);
        // Without a cruise the peak speed is 2/T; with one at V it takes
        // T = 1/V + accel_time.
        let accel_time = if 2.0 / duration <= v_max {
            duration / 2.0
        } else {
            duration - 1.0 / v_max
        };
        if accel_time <= 0.0 {
            return Err(Error::Limit {
                joint: vj + 1,
                kind: LimitKind::Speed,
                value: d[vj] * 2.0 / duration,
                limit: limits.speed[vj],
            });
        }
        let accel = 1.0 / (duration - accel_time) / accel_time;
        if accel > a_max * (1.0 + 1e-12) {
            return Err(Error::Limit {
                joint: aj + 1,
                kind: LimitKind::Acceleration,
                value: d[aj] * accel,
                limit: limits.accel[aj],
            });
        }
        Ok(Trajectory {
            start,
            goal,
            duration,
            accel_time,
        })
    }

    /// Position, velocity and acceleration at time `t` (at rest before the
    /// move and at the goal after it).
    pub fn sample(&self, t: f64) -> (Joints, Joints, Joints) {
        let (tt, ta) = (self.duration, self.accel_time);
        if t <= 0.0 {
            return (self.start, [0.0; 6], [0.0; 6]);
        }
        if t >= tt {
            // Exactly the goal: start + (goal − start) can miss it by an ulp.
            return (self.goal, [0.0; 6], [0.0; 6]);
        }
        let v = 1.0 / (tt - ta);
        let a = v / ta;
        let (p, dp, ddp) = if t < ta {
            (0.5 * a * t * t, a * t, a)
        } else if t <= tt - ta {
            (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
        } else {
            let r = tt - t;
            (1.0 - 0.5 * a * r * r, a * r, -a)
        };
        let d: Joints = std::array::from_fn(|i| self.goal[i] - self.start[i]);
        (
            std::array::from_fn(|i| self.start[i] + p * d[i]),
            std::array::from_fn(|i| dp * d[i]),
            std::array::from_fn(|i| ddp * d[i]),
        )
    }

    /// Peak speed of each joint as a fraction of its limit.
    pub fn peak_speed_fraction(&self, limits: &Limits) -> Joints {
        let peak = 1.0 / (self.duration - self.accel_time);
        std::array::from_fn(|i| peak * (self.goal[i] - self.start[i]).abs() / limits.speed[i])
    }
}

/// Position loop around the velocity servos: v = q̇_d + Kp e + Ki ∫e. The
/// integral removes the servos' droop under gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct JointController {
    pub kp: f64,
    pub ki: f64,
    integral: Joints,
}

impl Default for JointController {
    fn default() -> Self {
        JointController {
            kp: 12.0,
            ki: 40.0,
            integral: [0.0; 6],
        }
    }
}

impl JointController {
    /// Velocity command for the desired state, given the measured joints.
    /// The command never exceeds the speed limits: the feedback share is
    /// bounded by the headroom the trajectory leaves.
    pub fn command(
        &mut self,
        q_des: &Joints,
        qd_des: &Joints,
        q: &Joints,
        dt: f64,
        limits: &Limits,
    ) -> Joints {
        std::array::from_fn(|i| {
            let e = q_des[i] - q[i];
            self.integral[i] = (self.integral[i] + e * dt).clamp(-0.05, 0.05);
            let v = qd_des[i] + self.kp * e + self.ki * self.integral[i];
            v.clamp(-limits.speed[i], limits.speed[i])
        })
    }

    /// Forgets the integral (e.g. when the load changes).
    pub fn reset(&mut self) {
        self.integral = [0.0; 6];
    }
}

/// Peak joint speeds and tracking errors seen while executing.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct TrackingStats {
    /// Peak measured |q̇_i| / speed limit.
    pub peak_speed_fraction: Joints,
    /// Peak |q_des − q| over all joints (rad).
    pub peak_tracking_error: f64,
    /// Peak |τ_i| / torque limit.
    pub peak_torque_fraction: Joints,
}

impl TrackingStats {
    pub fn record(&mut self, qd: &Joints, error: f64, torque: &Joints, limits: &Limits) {
        for i in 0..6 {
            self.peak_speed_fraction[i] = self.peak_speed_fraction[i].max(qd[i].abs() / limits.speed[i]);
            self.peak_torque_fraction[i] =
                self.peak_torque_fraction[i].max(torque[i].abs() / limits.torque[i]);
        }
        self.peak_tracking_error = self.peak_tracking_error.max(error);
    }
}

/// Two moves, the second starting before the first has come to rest: its
/// displacement from the first's goal is added to the first's (so the path
/// bends near the via point instead of stopping there). The sum stays
/// within the limits the blend was made for ([`Blend::fastest`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    pub first: Trajectory,
    pub second: Trajectory,
    /// When the second move starts, on the first's clock (s).
    pub second_starts: f64,
}

impl Blend {
    /// The fastest blend `start` → `via` → `goal` of the moves
    /// `Trajectory::fastest` makes within `fractions` of the limits (the
    /// first's and the second's): the second starts as early as the sum
    /// stays within the larger fraction, in whole control periods `dt`, but
    /// not before the first starts to decelerate (a lift off the table is at
    /// least half done before the path turns). Where a joint reverses at the
    /// via point, the first's deceleration and the second's acceleration add
    /// up, so the first may take a smaller share of its fraction (down to
    /// 60 %) if that ends sooner.
    pub fn fastest(
        start: Joints,
        via: Joints,
        goal: Joints,
        limits: &Limits,
        fractions: (f64, f64),
        dt: f64,
    ) -> Result<Blend> {
        let second = Trajectory::fastest(via, goal, limits, fractions.1)?;
        let scaled = limits.scaled(fractions.0.max(fractions.1));
        let mut best: Option<Blend> = None;
        for share in [1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65, 0.6] {
            let first = Trajectory::fastest(start, via, limits, fractions.0 * share)?;
            let blend = Blend::earliest(first, second.clone(), &scaled, dt);
            if best
                .as_ref()
                .is_none_or(|b| blend.duration() < b.duration() - 1e-12)
            {
                best = Some(blend);
            }
        }
        Ok(best.expect("a share was tried"))
    }

    /// `second` starting as early as the sum stays within `limits`, but
    /// not before `first` decelerates; after it if nothing earlier is.
    fn earliest(first: Trajectory, second: Trajectory, limits: &Limits, dt: f64) -> Blend {
        // In whole periods: the first's end rounded up, its deceleration's
        // start likewise (never earlier than it).
        let steps = |t: f64| (t / dt - 1e-9).ceil().max(0.0) as usize;
        let (end, earliest) = (steps(first.duration), steps(first.duration - first.accel_time));
        let start_at = |k: usize| Blend {
            first: first.clone(),
            second: second.clone(),
            second_starts: k as f64 * dt,
        };
        (earliest..end)
            .map(start_at)
            .find(|b| b.within(limits))
            .unwrap_or_else(|| start_at(end))
    }

    pub fn duration(&self) -> f64 {
        self.second_starts + self.second.duration
    }

    /// Position, velocity and acceleration at time `t`.
    pub fn sample(&self, t: f64) -> (Joints, Joints, Joints) {
        if t >= self.duration() {
            // Exactly the goal, as a trajectory's end is.
            return (self.second.goal, [0.0; 6], [0.0; 6]);
        }
        let (q1, v1, a1) = self.first.sample(t);
        let (q2, v2, a2) = self.second.sample(t - self.second_starts);
        (
            std::array::from_fn(|i| q1[i] + (q2[i] - self.second.start[i])),
            std::array::from_fn(|i| v1[i] + v2[i]),
            std::array::from_fn(|i| a1[i] + a2[i]),
        )
    }

    /// Whether every joint's speed and acceleration stay within `limits`
    /// all along. Speeds are piecewise linear and accelerations piecewise
    /// constant between the moves' switching instants, so the speeds are
    /// checked there and the accelerations between them: exactly.
    pub fn within(&self, limits: &Limits) -> bool {
        let switches = |t: &Trajectory, t0: f64| {
            [0.0, t.accel_time, t.duration - t.accel_time, t.duration].map(|s| s + t0)
        };
        let mut at: Vec<f64> = switches(&self.first, 0.0)
            .into_iter()
            .chain(switches(&self.second, self.second_starts))
            .collect();
        at.sort_by(f64::total_cmp);
        let tol = 1.0 + 1e-9;
        let speeds_ok = at.iter().all(|&t| {
            // Either side of a switch (the speed is continuous; the sample
            // is not, at a trajectory's last instant).
            [t - 1e-12, t + 1e-12].iter().all(|&s| {
                let v = self.sample(s).1;
                (0..6).all(|i| v[i].abs() <= limits.speed[i] * tol)
            })
        });
        let accels_ok = at.windows(2).filter(|w| w[1] > w[0]).all(|w| {
            let a = self.sample(0.5 * (w[0] + w[1])).2;
            (0..6).all(|i| a[i].abs() <= limits.accel[i] * tol)
        });
        speeds_ok && accels_ok
    }
}
