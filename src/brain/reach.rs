//! How far the arm can throw at all, from its own kinematics and limits:
//! the fastest release the joint speed limits allow (every joint at its
//! limit, each turning the way that helps) against the release speed a
//! target needs. A target that needs more is out of reach of any swing;
//! one that needs less may be reached by a swing over all six joints.

use crate::brain::ballistics::{BallState, FlightModel};
use crate::brain::kinematics::{self, Joints};
use crate::brain::limits::Limits;
use nalgebra::{Point3, Vector3};

/// The largest speed of the held ball along `u` (unit) at pose `q` with
/// every joint at most at its speed limit: Σ |u · ∂p/∂θᵢ| · limitᵢ.
pub fn speed_bound(q: &Joints, u: &Vector3<f64>, limits: &Limits) -> f64 {
    let j = kinematics::space_jacobian(q);
    let p = (kinematics::forward(q) * Point3::from(kinematics::grip_in_ee())).coords;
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
