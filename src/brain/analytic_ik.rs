//! Every joint solution for a pose of the UR3's end effector, in closed
//! form: the arm's three parallel joints (2, 3, 4 about y) and its wrist
//! (joint 5 meets joint 4's axis and joint 6's) split the problem into
//! three small ones, as for any arm of the UR family.
//!
//! 1. The wrist centre (where joints 5 and 6 meet) moves with joints 1–4
//!    only, and joints 2–4 keep its offset along their axes (Table 1's y =
//!    0.11): joint 1 is one of two angles.
//! 2. The orientation is Ry(θ2 + θ3 + θ4) Rx(θ5) Ry(θ6), a y-x-y Euler
//!    decomposition: joint 5 is ± one angle, and joint 6 and the sum of
//!    2–4 follow.
//! 3. Joint 4's axis point is then a planar two-link problem for joints 2
//!    and 3 (the cosine law: elbow up or down).
//!
//! So at most 8 solutions, each checked against [`kinematics::forward`];
//! none where the wrist is aligned (θ5 = 0 or π, a continuum of them), which
//! the numerical [`kinematics::inverse`] handles.

use crate::brain::kinematics::{self, JOINT_POINTS, Joints};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};

/// A solution's largest error in position (m) and orientation (rad)
/// against the pose asked for.
const CHECK_TOLERANCE: f64 = 1e-9;

/// Nearer than this to an aligned wrist (|sin θ5|), joints 4 and 6 turn
/// about one axis and no single solution stands for the others.
const WRIST_ALIGNED: f64 = 1e-6;

/// Every joint solution (each angle in (−π, π]) that puts the ee frame M
/// at `target`; empty where none does or the wrist would be aligned.
pub fn solutions(target: &Isometry3<f64>) -> Vec<Joints> {
    let g = target * kinematics::home_ee().inverse();
    let mut found = Vec::with_capacity(8);
    for theta1 in base_angles(&g) {
        let g1 = rot_z(-theta1) * g;
        for (theta5, theta6, phi) in wrist_angles(&g1.rotation.to_rotation_matrix()) {
            for (theta2, theta3) in arm_angles(&g1, theta5, theta6) {
                let q = [theta1, theta2, theta3, phi - theta2 - theta3, theta5, theta6].map(kinematics::wrap);
                if reaches(&q, target) {
                    found.push(q);
                }
            }
        }
    }
    found
}

/// Joint 1's two angles that bring the wrist centre into the arm's plane
/// at its offset: Rz(−θ1) · P has y = 0.11.
fn base_angles(g: &Isometry3<f64>) -> Vec<f64> {
    let p = g * point(5);
    let (r, beta) = (p.x.hypot(p.y), p.y.atan2(p.x));
    let offset = JOINT_POINTS[5][1];
    if r < offset {
        return Vec::new();
    }
    let alpha = (offset / r).asin();
    vec![beta - alpha, beta - std::f64::consts::PI + alpha]
}

/// (θ5, θ6, θ2 + θ3 + θ4) for R = Ry(φ) Rx(θ5) Ry(θ6): its y row is
/// (s5 s6, c5, −s5 c6) and its y column (sφ s5, c5, cφ s5).
fn wrist_angles(r: &Rotation3<f64>) -> Vec<(f64, f64, f64)> {
    let m = r.matrix();
    let c5 = m[(1, 1)].clamp(-1.0, 1.0);
    let theta5 = c5.acos();
    if theta5.sin().abs() < WRIST_ALIGNED {
        return Vec::new();
    }
    [theta5, -theta5]
        .into_iter()
        .map(|t5| {
            let s5 = t5.sin();
            let theta6 = (m[(1, 0)] / s5).atan2(-m[(1, 2)] / s5);
            let phi = (m[(0, 1)] / s5).atan2(m[(2, 1)] / s5);
            (t5, theta6, phi)
        })
        .collect()
}

/// (θ2, θ3) that carry joint 4's axis point to where the pose puts it,
/// once joints 5 and 6 are undone: elbow one way and the other.
fn arm_angles(g1: &Isometry3<f64>, theta5: f64, theta6: f64) -> Vec<(f64, f64)> {
    let screws = kinematics::space_screws();
    let g2 = g1 * screws[5].exp(theta6).inverse() * screws[4].exp(theta5).inverse();
    let p = g2 * point(3);
    let (q2, q3, q4) = (point(1), point(2), point(3));
    let (ux, uz) = (p.x - q2.x, p.z - q2.z);
    let (l1, l2) = (q3.x - q2.x, q4.x - q3.x);
    let c3 = (ux * ux + uz * uz - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if c3.abs() > 1.0 + 1e-12 {
        return Vec::new();
    }
    let theta3 = c3.clamp(-1.0, 1.0).acos();
    [theta3, -theta3]
        .into_iter()
        .map(|t3| {
            // Ry(θ) turns the (x, z) plane by −θ.
            let (wx, wz) = (l1 + l2 * t3.cos(), -l2 * t3.sin());
            (wz.atan2(wx) - uz.atan2(ux), t3)
        })
        .collect()
}

fn reaches(q: &Joints, target: &Isometry3<f64>) -> bool {
    let at = kinematics::forward(q);
    let dp = (at.translation.vector - target.translation.vector).norm();
    let dr = (at.rotation.inverse() * target.rotation).angle();
    dp < CHECK_TOLERANCE && dr < CHECK_TOLERANCE
}

fn point(i: usize) -> Point3<f64> {
    Point3::from(Vector3::from(JOINT_POINTS[i]))
}

fn rot_z(angle: f64) -> Isometry3<f64> {
    let r = Rotation3::from_matrix_unchecked(Matrix3::new(
        angle.cos(),
        -angle.sin(),
        0.0,
        angle.sin(),
        angle.cos(),
        0.0,
        0.0,
        0.0,
        1.0,
    ));
    Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn differs(a: &Joints, b: &Joints) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| kinematics::wrap(x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Poses of arms drawn over the joints' ranges: each pose's solutions
    /// include the arm it came from, all reach it, and none repeats.
    #[test]
    fn every_solution_reaches_the_pose_and_the_arm_it_came_from_is_among_them() {
        let mut counts = [0usize; 9];
        for k in 1..400 {
            let q: Joints = std::array::from_fn(|i| {
                let h = crate::mujoco::halton(k, [2, 3, 5, 7, 11, 13][i]);
                kinematics::wrap((2.0 * h - 1.0) * std::f64::consts::PI)
            });
            let target = kinematics::forward(&q);
            let found = solutions(&target);
            assert!(
                found.iter().any(|s| differs(s, &q) < 1e-7),
                "arm {q:?} not among its pose's solutions {found:?}"
            );
            for (i, a) in found.iter().enumerate() {
                assert!(reaches(a, &target));
                for b in &found[i + 1..] {
                    assert!(differs(a, b) > 1e-6, "{a:?} twice");
                }
            }
            counts[found.len()] += 1;
        }
        // A pose of a drawn arm has 8 solutions unless a branch is out of reach.
        assert!(counts[8] > 200, "solutions per pose: {counts:?}");
    }

    #[test]
    fn an_unreachable_pose_has_no_solution_and_an_aligned_wrist_none_of_its_branch() {
        let far = Isometry3::translation(2.0, 0.0, 0.3) * kinematics::forward(&[0.0; 6]);
        assert!(solutions(&far).is_empty());
        // θ5 = 0: joints 4 and 6 turn about parallel axes, a continuum of
        // solutions with this shoulder; the other shoulder's wrist is not
        // aligned, and its four solutions stand.
        let q = [0.3, -1.0, 1.2, 0.4, 0.0, 0.5];
        let found = solutions(&kinematics::forward(&q));
        assert_eq!(found.len(), 4, "{found:?}");
        assert!(
            found
                .iter()
                .all(|s| (s[0] - q[0]).abs() > 1.0 && s[4].sin().abs() > 0.1)
        );
    }
}
