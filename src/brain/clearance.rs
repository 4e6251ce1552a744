//! Keeping the arm off the table: the lowest surface of the arm in a pose
//! and along a joint-space move, from the robot's own kinematics.
//!
//! A move between poses that are both high can still sweep the elbow along
//! the table top (the calibration's first presenting pose, reached from home
//! with the elbow down, did: it scraped the elbow 1 cm over the table and
//! swept a ball off it). Moves that are not meant to touch anything are
//! checked here before they are made.

use crate::brain::kinematics::{self, Joints};
use nalgebra::Vector3;

/// Radius of the thickest link around a joint's axis point (the UR3's
/// shoulder and elbow housings, 46 mm: `mjcf/robot.xml`).
pub const LINK_RADIUS: f64 = 0.046;

/// Radius around the grip point that the open fingers reach (m).
pub const HAND_RADIUS: f64 = 0.08;

/// Height above the table top (z = `table_z`) of the lowest surface of the
/// arm from the elbow on (the shoulder and base never move down).
pub fn lowest_point(q: &Joints, table_z: f64) -> f64 {
    let (joints, grip) = kinematics::joint_and_grip_points(q);
    let links = joints[2..].iter().map(|p| p.z - LINK_RADIUS);
    let hand = grip.z - HAND_RADIUS;
    links.chain(std::iter::once(hand)).fold(f64::INFINITY, f64::min) - table_z
}

/// Whether the straight joint-space move from `start` to `goal` (the path
/// every [`crate::brain::control::Trajectory`] takes) keeps the arm at least
/// `clearance` above the table, checked every 0.02 rad of the largest joint
/// change.
pub fn move_is_clear(start: &Joints, goal: &Joints, table_z: f64, clearance: f64) -> bool {
    poses_along(start, goal).all(|q| lowest_point(&q, table_z) >= clearance)
}

/// The poses of the straight joint-space move from `start` to `goal`, both
/// ends included, every 0.02 rad of the largest joint change: where the
/// checks of a move look.
fn poses_along<'a>(start: &'a Joints, goal: &'a Joints) -> impl Iterator<Item = Joints> + 'a {
    let span = (0..6).map(|i| (goal[i] - start[i]).abs()).fold(0.0, f64::max);
    let n = (span / 0.02).ceil().max(1.0) as usize;
    (0..=n).map(move |k| {
        let s = k as f64 / n as f64;
        std::array::from_fn(|i| start[i] + s * (goal[i] - start[i]))
    })
}

/// Whether the straight joint-space move from `start` to `goal` keeps the
/// arm at least as high above the table as it is at `goal` (to within a
/// millimetre): a reach that passes nothing lower than where it ends, 10
/// cm over a ball, passes over every ball.
pub fn stays_above(start: &Joints, goal: &Joints, table_z: f64) -> bool {
    move_is_clear(start, goal, table_z, lowest_point(goal, table_z) - 1e-3)
}

/// Distance (m) from `point` to the arm's surface in pose `q`: the links
/// from the shoulder on as capsules of [`LINK_RADIUS`] between their joint
/// points (the seed's Table 1 axis points), the hand and its open fingers
/// a ball of [`HAND_RADIUS`] about the grip point. Conservative: every link
/// is as thick as the thickest; negative inside.
pub fn distance_to_arm(q: &Joints, point: &Vector3<f64>) -> f64 {
    let (joints, grip) = kinematics::joint_and_grip_points(q);
    let links = joints[1..]
        .windows(2)
        .map(|w| segment_distance(point, &w[0], &w[1]) - LINK_RADIUS);
    let hand = (grip - point).norm() - HAND_RADIUS;
    links.chain(std::iter::once(hand)).fold(f64::INFINITY, f64::min)
}

/// The least [`distance_to_arm`] of `point` along the straight joint-space
/// move from `start` to `goal`, checked every 0.02 rad of the largest
/// joint change.
pub fn closest_approach(start: &Joints, goal: &Joints, point: &Vector3<f64>) -> f64 {
    poses_along(start, goal)
        .map(|q| distance_to_arm(&q, point))
        .fold(f64::INFINITY, f64::min)
}

/// Distance from `p` to the segment from `a` to `b`.
fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm_squared() > 0.0 {
        ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab - p).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_points_at_zero_are_table_1() {
        let p = kinematics::joint_points(&[0.0; 6]);
        for (p, t) in p.iter().zip(kinematics::JOINT_POINTS) {
            assert!((p - nalgebra::Vector3::from(t)).norm() < 1e-12);
        }
    }

    #[test]
    fn the_elbow_follows_the_shoulder() {
        // Shoulder lift −90°: the upper arm points straight up, the elbow
        // 0.244 m above the shoulder.
        let q = [0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
        let elbow = kinematics::joint_points(&q)[2];
        assert!((elbow.z - (0.152 + 0.244)).abs() < 1e-9, "{elbow}");
        assert!(elbow.x.abs() < 1e-9);
    }

    #[test]
    fn a_stretched_arm_on_the_table_is_not_clear_and_an_upright_one_is() {
        let flat = [0.0; 6];
        // Straight out at the shoulder's height: the hand hangs 0.2 m lower.
        assert!(lowest_point(&flat, 0.0) < 0.1);
        let h = std::f64::consts::FRAC_PI_2;
        let up = [0.0, -h, 0.0, -h, 0.0, 0.0];
        assert!(lowest_point(&up, 0.0) > 0.3);
        assert!(!move_is_clear(&up, &flat, 0.0, 0.1));
        assert!(move_is_clear(&up, &up, 0.0, 0.1));
    }

    #[test]
    fn a_point_on_a_link_is_inside_the_arm_and_one_far_off_is_far() {
        let q = [0.0; 6];
        // Halfway along the upper arm (Table 1: joints 2 and 3).
        let on = nalgebra::Vector3::new(0.122, 0.12, 0.152);
        assert!((distance_to_arm(&q, &on) + LINK_RADIUS).abs() < 1e-9);
        // 0.3 m above that point, straight up from a horizontal arm.
        let above = on + nalgebra::Vector3::new(0.0, 0.0, 0.3);
        assert!((distance_to_arm(&q, &above) - (0.3 - LINK_RADIUS)).abs() < 1e-9);
        let grip = kinematics::grip_position(&q);
        assert!(distance_to_arm(&q, &grip) <= -HAND_RADIUS + 1e-9);
    }

    #[test]
    fn a_move_s_closest_approach_is_where_it_passes_a_point() {
        // The base turns the stretched arm half a turn: the grip sweeps a
        // half circle through the point on its far side.
        let start = [0.0; 6];
        let goal = [std::f64::consts::PI, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mid: Joints = [std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0];
        let passed = kinematics::grip_position(&mid);
        assert!(closest_approach(&start, &goal, &passed) < -HAND_RADIUS + 1e-3);
        assert!(distance_to_arm(&start, &passed) > 0.3);
        assert!(distance_to_arm(&goal, &passed) > 0.3);
    }
}
