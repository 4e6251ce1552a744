//! UR3 kinematics from the seed report: forward kinematics by the product of
//! exponentials (its M and screw axes, Tables 1–2), the seed's analytic
//! inverse kinematics for top-down grasps, and a general damped-least-squares
//! inverse kinematics that honours the joint limits (every solution of a
//! pose in closed form: [`crate::brain::analytic_ik`]).
//!
//! Pure math on the robot's nominal geometry: no simulator involved.

use crate::error::{Error, Result, Unreachable};
use nalgebra::{
    Isometry3, Matrix3, Matrix6, Point3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

/// Joint vector of the arm.
pub use crate::io::Joints;

/// Seed, Table 1 (joint 4 at y = 0.027: the report's 0.27 is a typo).
pub const JOINT_POINTS: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [0.0, 0.12, 0.152],
    [0.244, 0.12, 0.152],
    [0.457, 0.027, 0.152],
    [0.457, 0.11, 0.152],
    [0.54, 0.11, 0.152],
];
/// Seed, Table 2: the joints' rotation axes ω at the zero pose.
pub const JOINT_AXES: [[f64; 3]; 6] = [
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
];
/// Seed: the end-effector frame M at the zero pose (site `ee`).
pub fn home_ee() -> Isometry3<f64> {
    let r = Matrix3::new(0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0);
    Isometry3::from_parts(
        Translation3::new(0.54, 0.251, 0.2055),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

/// The `grip` point (where a held ball's centre sits) in the ee frame M:
/// on joint 6's axis, 0.141 m beyond joint 6, i.e. 0.0535 m below M's origin
/// at the zero pose.
pub fn grip_in_ee() -> Vector3<f64> {
    // World offset at zero pose is (0, 0, -0.0535); M's rotation maps ee
    // coordinates to world, so in ee coordinates it is R^T (0, 0, -0.0535).
    home_ee().rotation.inverse() * Vector3::new(0.0, 0.0, -0.0535)
}

/// A screw axis S = (ω, v) with v = −ω × q.
#[derive(Debug, Clone, Copy)]
pub struct Screw {
    pub omega: Vector3<f64>,
    pub v: Vector3<f64>,
}

impl Screw {
    /// `e^{[S] θ}` for a revolute screw (|ω| = 1), by Rodrigues' formula.
    pub fn exp(&self, theta: f64) -> Isometry3<f64> {
        let w = self.omega;
        let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(w), theta);
        let wx = w.cross_matrix();
        let g = Matrix3::identity() * theta + (1.0 - theta.cos()) * wx + (theta - theta.sin()) * wx * wx;
        Isometry3::from_parts(
            Translation3::from(g * self.v),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }
}

/// The seed's screw axes in the space (base) frame.
pub fn space_screws() -> [Screw; 6] {
    std::array::from_fn(|i| {
        let omega = Vector3::from(JOINT_AXES[i]);
        let q = Vector3::from(JOINT_POINTS[i]);
        Screw {
            omega,
            v: -omega.cross(&q),
        }
    })
}

/// Joint ranges of the UR3 (±360° on every joint, from the datasheet).
pub const JOINT_LIMIT: f64 = 2.0 * std::f64::consts::PI;

/// Pose of the ee frame (M) for joint angles θ: `T = e^{[S1]θ1} ⋯ e^{[S6]θ6} M`.
pub fn forward(theta: &Joints) -> Isometry3<f64> {
    let screws = space_screws();
    let mut t = Isometry3::identity();
    for (s, &q) in screws.iter().zip(theta) {
        t *= s.exp(q);
    }
    t * home_ee()
}

/// World positions of the six joints' axis points (Table 1's points, carried
/// by the joints before each): where the links' joints are.
pub fn joint_points(theta: &Joints) -> [Vector3<f64>; 6] {
    joint_and_grip_points(theta).0
}

/// The joints' axis points and the grip point, from one pass of the
/// product of exponentials (the clearance checks need both, thousands of
/// times a tour); each the same, to the bit, as [`joint_points`] and
/// [`grip_position`] give.
pub fn joint_and_grip_points(theta: &Joints) -> ([Vector3<f64>; 6], Vector3<f64>) {
    let screws = space_screws();
    let mut t = Isometry3::identity();
    let points = std::array::from_fn(|i| {
        let p = (t * Point3::from(Vector3::from(JOINT_POINTS[i]))).coords;
        t *= screws[i].exp(theta[i]);
        p
    });
    (points, grip_of(&t))
}

/// The grip point of the arm whose joints' exponentials multiply to `t`.
fn grip_of(t: &Isometry3<f64>) -> Vector3<f64> {
    ((t * home_ee()) * Point3::from(grip_in_ee())).coords
}

/// World position of the grip point.
pub fn grip_position(theta: &Joints) -> Vector3<f64> {
    (forward(theta) * Point3::from(grip_in_ee())).coords
}

/// Space Jacobian (6 × 6, rows ω then v) at θ: column i is `Ad(e^{[S1]θ1}⋯) S_i`.
pub fn space_jacobian(theta: &Joints) -> Matrix6<f64> {
    forward_and_jacobian(theta).1
}

/// [`forward`] and [`space_jacobian`] from one pass of the exponentials
/// (the inverse kinematics needs both at every iteration); each the same,
/// to the bit, as the function alone gives.
pub fn forward_and_jacobian(theta: &Joints) -> (Isometry3<f64>, Matrix6<f64>) {
    let screws = space_screws();
    let mut j = Matrix6::zeros();
    let mut t = Isometry3::identity();
    for i in 0..6 {
        let r = t.rotation;
        let p = t.translation.vector;
        let w = r * screws[i].omega;
        let v = p.cross(&w) + r * screws[i].v;
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&w);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&v);
        t *= screws[i].exp(theta[i]);
    }
    (t * home_ee(), j)
}

/// Lateral offset of the grip point from the arm's vertical plane in a
/// top-down grasp (Table 1: joint 4 at y = 0.027 plus the 0.083 m wrist 1–2
/// offset = joint 5 at y = 0.11).
const TOPDOWN_OFFSET: f64 = 0.11;
/// Joint 5 to joint 6 (along joint 5's axis).
const WRIST2_TO_WRIST3: f64 = 0.083;
/// Joint 6 to the grip point (along joint 6's axis).
const WRIST3_TO_GRIP: f64 = 0.141;
/// Shoulder height, upper arm and forearm lengths (L01, L03, L05 in the seed).
const SHOULDER_Z: f64 = 0.152;
const UPPER_ARM: f64 = 0.244;
const FOREARM: f64 = 0.213;

/// The seed's analytic inverse kinematics for a top-down grasp: joint angles
/// that put the grip point at `grip` with the hand pointing straight down.
///
/// As in the seed: θ1 = β − α from the base angle β of the target and the
/// angle α that the wrist's lateral offset subtends; θ2, θ3 from the cosine
/// law in the arm plane (elbow up); θ4 = −(θ2 + θ3) keeps joint 5's axis
/// horizontal; θ5 fixed; θ6 = θ1 + 90°. Differences from the report, all from
/// this model's axis directions (Table 2): θ5 = −π/2 (the report's +π/2 is
/// for its mirrored wrist axis), α = asin(b/l) (the report's arccos is of the
/// complementary angle of its figure), and angles measured with Table 2's
/// +y axes, under which a positive θ2 lowers the arm.
fn unreachable(target: &Vector3<f64>, reason: Unreachable) -> Error {
    Error::Unreachable {
        target: [target.x, target.y, target.z],
        reason,
    }
}

pub fn topdown_ik(grip: &Vector3<f64>) -> Result<Joints> {
    let l = grip.x.hypot(grip.y);
    if !grip.iter().all(|v| v.is_finite()) {
        return Err(unreachable(grip, Unreachable::NotFinite));
    }
    if l <= TOPDOWN_OFFSET {
        return Err(unreachable(
            grip,
            Unreachable::InsideWristOffset {
                distance: l,
                offset: TOPDOWN_OFFSET,
            },
        ));
    }
    let beta = grip.y.atan2(grip.x);
    let alpha = (TOPDOWN_OFFSET / l).asin();
    let theta1 = beta - alpha;
    // In the arm plane: horizontal reach of joint 4 and its height.
    let x4 = (l * l - TOPDOWN_OFFSET * TOPDOWN_OFFSET).sqrt() - WRIST2_TO_WRIST3;
    let z4 = grip.z + WRIST3_TO_GRIP;
    let (dx, dz) = (x4, z4 - SHOULDER_Z);
    let r = dx.hypot(dz);
    let (max, min) = (UPPER_ARM + FOREARM, (UPPER_ARM - FOREARM).abs());
    if r > max {
        return Err(unreachable(
            grip,
            Unreachable::TooFar {
                by: r - max,
                reach: max,
            },
        ));
    }
    if r < min {
        return Err(unreachable(grip, Unreachable::TooClose { by: min - r }));
    }
    // Cosine law (seed: β and γ of Fig. 9).
    let cos_gamma =
        ((UPPER_ARM.powi(2) + FOREARM.powi(2) - r * r) / (2.0 * UPPER_ARM * FOREARM)).clamp(-1.0, 1.0);
    let theta3 = std::f64::consts::PI - cos_gamma.acos();
    let psi = (-dz).atan2(dx);
    let theta2 = psi - (FOREARM * theta3.sin()).atan2(UPPER_ARM + FOREARM * theta3.cos());
    let theta4 = -(theta2 + theta3);
    let theta5 = -std::f64::consts::FRAC_PI_2;
    let theta6 = theta1 + std::f64::consts::FRAC_PI_2;
    Ok([theta1, theta2, theta3, theta4, theta5, theta6])
}

/// Wraps an angle into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = a.rem_euclid(t);
    if w > std::f64::consts::PI { w - t } else { w }
}

/// Options of the general inverse kinematics.
#[derive(Debug, Clone, Copy)]
pub struct IkOptions {
    pub max_iterations: usize,
    /// Damping λ of the least-squares step.
    pub damping: f64,
    /// Convergence: position (m) and orientation (rad) error.
    pub tolerance: f64,
    /// Extra starts (perturbed copies of the initial guess) when a start fails.
    pub restarts: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iterations: 300,
            damping: 1e-3,
            tolerance: 1e-10,
            restarts: 16,
        }
    }
}

/// Error twist (ω, v) taking `current` to `target`, in the space frame.
fn pose_error(current: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let dr = target.rotation * current.rotation.inverse();
    let w = dr.scaled_axis();
    let p = current.translation.vector;
    let dp = target.translation.vector - p;
    // Spatial twist: v = dp − ω × p (velocity of the point at the origin).
    let v = dp - w.cross(&p);
    let mut e = Vector6::zeros();
    e.fixed_rows_mut::<3>(0).copy_from(&w);
    e.fixed_rows_mut::<3>(3).copy_from(&v);
    e
}

/// Joint angles putting the ee frame M at `target`, within the joint
/// limits, nearest to `seed` among the solutions found (damped least
/// squares on the space Jacobian, restarted from perturbed guesses).
pub fn inverse(target: &Isometry3<f64>, seed: &Joints, opts: &IkOptions) -> Result<Joints> {
    let mut best: Option<(Joints, f64)> = None;
    let mut closest_err = f64::INFINITY;
    for attempt in 0..=opts.restarts {
        let mut q = *seed;
        if attempt > 0 {
            // Deterministic spread of starts around the seed.
            for (i, qi) in q.iter_mut().enumerate() {
                let h = crate::mujoco::halton(attempt as i32, [2, 3, 5, 7, 11, 13][i]);
                *qi += (2.0 * h - 1.0) * std::f64::consts::PI;
            }
        }
        let mut err = f64::INFINITY;
        for _ in 0..opts.max_iterations {
            let (at, j) = forward_and_jacobian(&q);
            let e = pose_error(&at, target);
            let (ew, ev) = (
                e.fixed_rows::<3>(0).norm(),
                (target.translation.vector - at.translation.vector).norm(),
            );
            err = ew.max(ev);
            if err < opts.tolerance {
                break;
            }
            // Damping shrinks with the error (Levenberg–Marquardt style): it
            // keeps steps sane far from the target, and near a singular pose
            // (elbow straight, wrist aligned) a fixed λ would stall the last
            // 1e-8 of the convergence.
            let lambda2 = opts.damping.powi(2) * (err / 1e-3).min(1.0);
            let jjt = j * j.transpose() + Matrix6::identity() * lambda2;
            let Some(step) = jjt.lu().solve(&e).map(|x| j.transpose() * x) else {
                break;
            };
            for i in 0..6 {
                q[i] = (q[i] + step[i]).clamp(-JOINT_LIMIT, JOINT_LIMIT);
            }
        }
        closest_err = closest_err.min(err);
        if err < opts.tolerance.max(1e-9) {
            // Prefer the solution nearest the seed, modulo full turns where the range allows.
            for (i, qi) in q.iter_mut().enumerate() {
                let mut c = seed[i] + wrap(*qi - seed[i]);
                if c.abs() > JOINT_LIMIT {
                    c = *qi;
                }
                *qi = c;
            }
            let dist: f64 = q.iter().zip(seed).map(|(a, b)| (a - b).powi(2)).sum();
            if best.is_none_or(|(_, d)| dist < d) {
                best = Some((q, dist));
            }
            if attempt == 0 {
                break;
            }
        }
    }
    best.map(|(q, _)| q).ok_or_else(|| {
        unreachable(
            &target.translation.vector,
            Unreachable::NoSolution {
                closest_error: closest_err,
            },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_pose_is_m() {
        let t = forward(&[0.0; 6]);
        assert!((t.translation.vector - home_ee().translation.vector).norm() < 1e-15);
        assert!((grip_position(&[0.0; 6]) - Vector3::new(0.54, 0.251, 0.152)).norm() < 1e-12);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let q = [0.3, -0.7, 1.1, 0.2, -0.5, 0.9];
        let j = space_jacobian(&q);
        let t0 = forward(&q);
        for i in 0..6 {
            let mut qp = q;
            qp[i] += 1e-7;
            let e = pose_error(&t0, &forward(&qp)) / 1e-7;
            assert!(
                (e - j.column(i)).norm() < 1e-5,
                "column {i}: {e} vs {}",
                j.column(i)
            );
        }
    }
}
