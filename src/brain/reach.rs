//! How far the arm can throw at all, from its own kinematics and limits:
//! the fastest release the joint speed limits allow (every joint at its
//! limit, each turning the way that helps) against the release speed a
//! target needs. A target that needs more is out of reach of any swing;
//! one that needs less may be reached by a swing over all six joints.

use crate::brain::ballistics::{BallState, FlightModel};
use crate::brain::clearance;
use crate::brain::kinematics::{self, Joints};
use crate::brain::limits::Limits;
use nalgebra::{Point3, Vector3};

/// The largest speed of the held ball along `u` (unit) at pose `q` with
/// every joint at most at its speed limit: Σ |u · ∂p/∂θᵢ| · limitᵢ.
pub fn speed_bound(q: &Joints, u: &Vector3<f64>, limits: &Limits) -> f64 {
    let (ee, j) = kinematics::forward_and_jacobian(q);
    let p = (ee * Point3::from(kinematics::grip_in_ee())).coords;
    (0..6)
        .map(|i| {
            let w = Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]);
            let v = Vector3::new(j[(3, i)], j[(4, i)], j[(5, i)]);
            // The point's velocity per unit joint speed.
            u.dot(&(v + w.cross(&p))).abs() * limits.speed[i]
        })
        .sum()
}

/// The fastest release towards +x at `elevation` (rad above horizontal)
/// over poses whose ball lies above the table (`min_z`), searched on a
/// Halton set of `samples` poses; returns the speed and the pose.
pub fn fastest_release(elevation: f64, limits: &Limits, samples: usize, min_z: f64) -> (f64, Joints) {
    let u = Vector3::new(elevation.cos(), 0.0, elevation.sin());
    let primes = [2, 3, 5, 7, 11, 13];
    (1..=samples)
        .map(|k| -> Joints {
            std::array::from_fn(|i| {
                let (lo, hi) = limits.position[i];
                let (lo, hi) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
                lo + (hi - lo) * crate::mujoco::halton(k as i32, primes[i])
            })
        })
        .filter(|q| kinematics::grip_position(q).z >= min_z)
        .map(|q| (speed_bound(&q, &u, limits), q))
        .fold((0.0, [0.0; 6]), |best, c| if c.0 > best.0 { c } else { best })
}

/// The least release speed at `elevation` from `from` that brings the ball
/// (with `flight`'s drag) down through height `to.z` at `to`'s horizontal
/// distance or beyond; by bisection.
pub fn needed_speed(flight: &FlightModel, from: &Vector3<f64>, to: &Vector3<f64>, elevation: f64) -> f64 {
    let range = (to - from).xy().norm();
    let carries = |speed: f64| {
        let dir = Vector3::new(elevation.cos(), 0.0, elevation.sin());
        let mut s = BallState {
            pos: Vector3::new(0.0, 0.0, from.z),
            vel: dir * speed,
            omega: Vector3::zeros(),
        };
        for _ in 0..5000 {
            let next = flight.step(&s, 1e-3);
            if next.vel.z < 0.0 && next.pos.z < to.z {
                return next.pos.x >= range;
            }
            s = next;
        }
        true
    };
    let (mut lo, mut hi) = (0.0, 20.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if carries(mid) { hi = mid } else { lo = mid }
    }
    hi
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        crate::brain::knowledge::Knowledge::load(crate::plant::BallKind::Seed)
            .unwrap()
            .limits
    }

    #[test]
    fn the_bound_is_every_joint_at_its_limit() {
        let l = limits();
        let q = [0.3, -1.2, 1.0, -0.5, 0.4, 0.2];
        let u = Vector3::new(0.6, 0.0, 0.8);
        // No joint-speed vector within the limits moves the ball faster
        // along u than the bound; the best corner reaches it.
        let j = kinematics::space_jacobian(&q);
        let p = kinematics::grip_position(&q);
        let along = |qd: &[f64; 6]| -> f64 {
            (0..6)
                .map(|i| {
                    let w = Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]);
                    let v = Vector3::new(j[(3, i)], j[(4, i)], j[(5, i)]);
                    u.dot(&(v + w.cross(&p))) * qd[i]
                })
                .sum()
        };
        let bound = speed_bound(&q, &u, &l);
        let mut best: f64 = 0.0;
        for corner in 0..64 {
            let qd: [f64; 6] = std::array::from_fn(|i| {
                if corner >> i & 1 == 1 {
                    l.speed[i]
                } else {
                    -l.speed[i]
                }
            });
            best = best.max(along(&qd));
        }
        assert!((best - bound).abs() < 1e-9, "{best} {bound}");
    }

    #[test]
    fn a_faster_throw_carries_farther() {
        let f = crate::brain::knowledge::flight_model(crate::plant::BallKind::Pingpong);
        let from = Vector3::new(0.0, 0.0, 0.7);
        let near = needed_speed(&f, &from, &Vector3::new(1.5, 0.0, 0.11), 0.7);
        let far = needed_speed(&f, &from, &Vector3::new(2.3, 0.0, 0.12), 0.7);
        assert!(far > near && near > 3.0, "{near} {far}");
    }
}

/// The fastest speed `s` of the held ball exactly along `u` (unit) at pose
/// `q` within the joint speed limits, and the joint speeds that give it: the
/// linear programme max s subject to J·q̇ = s·u, |q̇ᵢ| ≤ limitᵢ. At its
/// optimum at least four joints are at a limit (seven unknowns, three
/// equalities), so every choice of two free joints and the signs of the
/// other four is solved (at most 240 3×3 systems); `None` if no joint motion moves
/// the ball along `u`.
pub fn exact_speed(q: &Joints, u: &Vector3<f64>, limits: &Limits) -> Option<(f64, Joints)> {
    let a = point_jacobian(q, limits);
    // A joint that does not move the ball (wrist 3: the ball sits on its
    // axis) stays still rather than spin the hand for nothing.
    let scale = a.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let moves: Vec<usize> = (0..6).filter(|&i| a[i].norm() > 1e-9 * scale).collect();
    let mut best: Option<(f64, Joints)> = None;
    for (n, &f0) in moves.iter().enumerate() {
        for &f1 in &moves[n + 1..] {
            let saturated: Vec<usize> = moves.iter().copied().filter(|&i| i != f0 && i != f1).collect();
            for signs in 0..1u32 << saturated.len() {
                let mut y = [0.0; 6];
                for (b, &i) in saturated.iter().enumerate() {
                    y[i] = if signs >> b & 1 == 1 { 1.0 } else { -1.0 };
                }
                let rhs = -saturated.iter().map(|&i| a[i] * y[i]).sum::<Vector3<f64>>();
                let m = nalgebra::Matrix3::from_columns(&[a[f0], a[f1], -u]);
                let Some(x) = m.lu().solve(&rhs) else { continue };
                if x[0].abs() > 1.0 + 1e-9 || x[1].abs() > 1.0 + 1e-9 || x[2] <= 0.0 {
                    continue;
                }
                if best.is_none_or(|(s, _)| x[2] > s) {
                    y[f0] = x[0];
                    y[f1] = x[1];
                    best = Some((x[2], std::array::from_fn(|i| y[i] * limits.speed[i])));
                }
            }
        }
    }
    best
}

/// The held ball's velocity per unit of each joint's speed limit at `q`.
fn point_jacobian(q: &Joints, limits: &Limits) -> [Vector3<f64>; 6] {
    let (ee, j) = kinematics::forward_and_jacobian(q);
    let p = (ee * Point3::from(kinematics::grip_in_ee())).coords;
    std::array::from_fn(|i| {
        let w = Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]);
        let v = Vector3::new(j[(3, i)], j[(4, i)], j[(5, i)]);
        (v + w.cross(&p)) * limits.speed[i]
    })
}
/// What a long throw's release must keep to: the ball this high (m), the
/// arm this far over the table at the release and all along the swing.
#[derive(Debug, Clone, Copy)]
pub struct ReleaseRules {
    pub min_ball_z: f64,
    pub release_clearance: f64,
    pub swing_clearance: f64,
    /// Fractions of the speed and acceleration limits the swing may use.
    pub speed_fraction: f64,
    pub accel_fraction: f64,
}

impl Default for ReleaseRules {
    fn default() -> Self {
        ReleaseRules {
            min_ball_z: 0.3,
            release_clearance: 0.08,
            swing_clearance: 0.05,
            speed_fraction: 0.99,
            accel_fraction: 0.9,
        }
    }
}

/// How far along +x the fastest release along the throw from `pose` (base
/// at zero) at `elevation` carries `flight`'s ball before it comes down
/// through height `to_z`; `None` if the pose breaks one of `rules` (the
/// swing through it is a straight line in joint space, checked whole).
pub fn long_carry(
    pose: &Joints,
    elevation: f64,
    flight: &FlightModel,
    limits: &Limits,
    to_z: f64,
    rules: &ReleaseRules,
) -> Option<f64> {
    let p = kinematics::grip_position(pose);
    if p.z < rules.min_ball_z || clearance::lowest_point(pose, 0.0) < rules.release_clearance {
        return None;
    }
    let u = Vector3::new(elevation.cos(), 0.0, elevation.sin());
    let (s, qd) = exact_speed(pose, &u, limits)?;
    let t = (0..6)
        .map(|i| qd[i].abs() / (rules.accel_fraction * limits.accel[i]))
        .fold(0.0, f64::max);
    let wind_up: Joints = std::array::from_fn(|i| pose[i] - qd[i] * t / 2.0);
    let end: Joints = std::array::from_fn(|i| pose[i] + qd[i] * t / 2.0);
    if !clearance::move_is_clear(&wind_up, &end, 0.0, rules.swing_clearance) {
        return None;
    }
    let ball = BallState {
        pos: p,
        vel: u * s * rules.speed_fraction,
        omega: Vector3::zeros(),
    };
    let (c, _) = flight.cross_descending(&ball, to_z, 1e-3, 3.0)?;
    Some(c.pos.x)
}

/// The release pose (base at zero) whose [`long_carry`] at `elevation` is
/// longest, searched over `samples` Halton poses, then climbed from the best
/// `climbs` of them by seeded random steps; returns the carry and the pose.
pub fn design_long_release(
    elevation: f64,
    flight: &FlightModel,
    limits: &Limits,
    to_z: f64,
    rules: &ReleaseRules,
    (samples, climbs): (usize, usize),
) -> (f64, Joints) {
    use rand::{RngExt, SeedableRng};
    let carry = |q: &Joints| long_carry(q, elevation, flight, limits, to_z, rules).unwrap_or(f64::MIN);
    let primes = [3, 5, 7, 11, 13];
    let mut starts: Vec<(f64, Joints)> = (1..=samples)
        .map(|k| {
            let q: Joints = std::array::from_fn(|i| match i {
                0 => 0.0,
                _ => std::f64::consts::PI * (2.0 * crate::mujoco::halton(k as i32, primes[i - 1]) - 1.0),
            });
            (carry(&q), q)
        })
        .collect();
    starts.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut best = (f64::MIN, [0.0; 6]);
    for &(mut c, mut q) in starts.iter().take(climbs) {
        let mut step: f64 = 0.2;
        for _ in 0..3000 {
            let next: Joints = std::array::from_fn(|i| match i {
                0 => 0.0,
                _ => q[i] + step * (rng.random::<f64>() - 0.5),
            });
            let cn = carry(&next);
            if cn > c {
                (c, q) = (cn, next);
            } else {
                step = (step * 0.998).max(0.005);
            }
        }
        if c > best.0 {
            best = (c, q);
        }
    }
    best
}

#[cfg(test)]
mod exact_tests {
    use super::*;

    #[test]
    fn the_exact_release_is_along_the_throw_within_every_limit_and_below_the_bound() {
        let l = crate::brain::knowledge::Knowledge::load(crate::plant::BallKind::Seed)
            .unwrap()
            .limits;
        let q = [0.0, -1.765, -0.408, -0.996, -1.206, 0.718];
        let u = Vector3::new(0.8, 0.0, 0.6);
        let (s, qd) = exact_speed(&q, &u, &l).unwrap();
        let a = point_jacobian(&q, &l);
        let v: Vector3<f64> = (0..6).map(|i| a[i] * (qd[i] / l.speed[i])).sum();
        assert!((v - u * s).norm() < 1e-9, "{v} {s}");
        assert!((0..6).all(|i| qd[i].abs() <= l.speed[i] + 1e-9), "{qd:?}");
        assert!(s <= speed_bound(&q, &u, &l) + 1e-9);
        // Wrist 3 does not move the ball on its axis: it stays still.
        assert_eq!(qd[5], 0.0);
        // No joint-speed vector along u beats it: the arm's swing alone
        // (joints 2–4) gives less.
        let arm = exact_speed(
            &q,
            &u,
            &Limits {
                speed: [0.0, l.speed[1], l.speed[2], l.speed[3], 0.0, 0.0],
                ..l
            },
        );
        assert!(arm.is_none_or(|(sa, _)| sa < s));
    }
}
