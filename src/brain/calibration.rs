//! Hand–eye calibration of the overhead camera, run by the robot itself.
//!
//! With its hand empty and open, the robot shows the marker on its grip
//! point (a ball-coloured sphere, `mjcf/hand.xml`) to the camera in several
//! poses spread over the view at different heights. In each pose it takes
//! the overhead image, finds the marker's silhouette centroid, and computes
//! where the marker's centre is from its own kinematics (the encoders and the
//! marker's place on the hand in its own model). The camera's pose (position and rotation, 6 DoF) is
//! then fitted by Levenberg–Marquardt to those pairs, with the intrinsics
//! known nominally ([`NOMINAL_FOVY_DEG`], the image size) and starting from
//! the nominal mount ([`nominal_camera`]). The model of what the detector
//! measures is the silhouette centroid of a sphere
//! ([`PinholeCamera::sphere_centroid`]), not the projection of its centre.
//!
//! Nothing here reads the camera from the simulation: the world only renders
//! the image and moves the arm. The marker, unlike a held ball, needs no
//! camera to be placed in the hand first, so the calibration comes before
//! anything else the camera is used for.

use crate::brain::kinematics::{self, Joints};
use crate::brain::knowledge::Knowledge;
use crate::brain::runner::{FINGERS_OPEN, Runner};
use crate::brain::tour::{self, TourSpec};
use crate::brain::vision::{DetectorConfig, PinholeCamera, ball_coloured_blobs};
use crate::error::{Error, Result};
use crate::io::Window;
use crate::layout::Table;
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};
use serde::Serialize;
use std::cell::RefCell;

/// The brain's nominal camera spec: vertical field of view (degrees) of the
/// overhead camera, as its datasheet would give it (the lens is not
/// calibrated here, only the mount).
pub const NOMINAL_FOVY_DEG: f64 = 40.0;

/// The nominal camera over `table` (the mount drawing: the optical centre
/// over the table's middle line, `layout::Table::overhead_camera`), looking
/// straight down, image +x = world +x, image up = world +y.
pub fn nominal_camera(table: Table, width: u32, height: u32) -> PinholeCamera {
    PinholeCamera::from_pose(
        width,
        height,
        NOMINAL_FOVY_DEG,
        Vector3::from(table.overhead_camera()),
        Matrix3::identity(),
    )
}

/// Parameters of a calibration run.
#[derive(Debug, Clone)]
pub struct CalibrationConfig {
    /// Where the held ball's centre is shown to the camera (world, m).
    pub ball_targets: Vec<Vector3<f64>>,
    /// Image size used for the measurements.
    pub image_size: (u32, u32),
    /// Colour and shape thresholds of the ball detector (its blobs are used).
    pub detector: DetectorConfig,
    /// Fraction of the speed and acceleration limits for the moves.
    pub speed_fraction: f64,
    /// Time to hold still before each image (s).
    pub settle_s: f64,
    /// A pose counts only if the blob's area is within this ratio of a whole
    /// ball's silhouette at the nominal camera. The three fingertips cover
    /// about 15 % of it, evenly around the centre (measured 0.83–0.87); less
    /// means the arm or the image edge hides part of the ball, and the
    /// centroid would be pulled aside.
    pub area_ratio: (f64, f64),
    /// How far (px at 640 × 480) from where the nominal camera would see it
    /// the held ball may be found: a mount off by 2 cm or 1° shifts it by
    /// about 15 px.
    pub search_radius_px: f64,
    /// Fewest poses for a solution.
    pub min_poses: usize,
    /// Height above the table (m) that the arm keeps in and between the
    /// poses: balls lie there.
    pub clearance: f64,
}

impl Default for CalibrationConfig {
    fn default() -> Self {
        // 12 places over the part of the view the arm reaches (a ring
        // sector around its base) on three heights, visited in a snake so
        // that each move is short; at least 0.3 m up, so that the forearm
        // below the hand stays clear of the balls on the table.
        let ball_targets = (0..8)
            .map(|k| {
                let (level, i) = (k / 4, k % 4);
                let i = if level % 2 == 0 { i } else { 3 - i };
                let a = [-40.0_f64, -14.0, 14.0, 40.0][i].to_radians();
                let r = [0.26, 0.40][(i + level) % 2];
                let z = [0.32, 0.58][level];
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect();
        CalibrationConfig {
            ball_targets,
            // Twice the episode's 640 x 480: the pixel grid is the error's
            // main source (1.8 mm at 640 x 480 with 16 poses, 0.5 mm here).
            image_size: (1280, 960),
            detector: DetectorConfig::default(),
            speed_fraction: 0.9,
            // The image and the encoders are read at the same tick, so the
            // arm need not be still, only past the move's overshoot.
            settle_s: 0.05,
            area_ratio: (0.82, 1.15),
            search_radius_px: 20.0,
            min_poses: 6,
            // The tallest ball (50 mm) and 3 cm to spare.
            clearance: 0.08,
        }
    }
}

/// One pose of the calibration: what the robot knew and what it saw.
#[derive(Debug, Clone, Serialize)]
pub struct Sighting {
    /// Joint angles as the encoders read them.
    pub q: Joints,
    /// The marker's centre from the robot's own kinematics (m).
    pub ball: [f64; 3],
    /// Its silhouette centroid in the image (continuous pixel coordinates).
    pub centroid: [f64; 2],
    /// Blob area over that of a whole ball at the nominal camera.
    pub area_ratio: f64,
}

/// The result: the fitted camera and how well it explains the images.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The calibrated camera, at the image size of the calibration.
    pub camera: PinholeCamera,
    /// Root-mean-square reprojection error over the poses (px).
    pub rms_px: f64,
    pub poses_used: usize,
    pub observations: Vec<Sighting>,
}

impl Calibration {
    /// The calibrated camera at another image size (same field of view).
    pub fn camera_at(&self, width: u32, height: u32) -> PinholeCamera {
        PinholeCamera::from_pose(
            width,
            height,
            NOMINAL_FOVY_DEG,
            self.camera.position,
            self.camera.rotation,
        )
    }
}

/// The ee pose that puts the held ball's centre at `ball` with the hand's
/// axis (ee +x, joint 6's axis, from the palm to the grip; the grip lies
/// 0.0535 m along ee +y, off the frame's origin) pointing at the nominal
/// camera:
/// the camera then looks into the hand along its axis, the palm behind the
/// ball and the three fingers spread evenly around it.
fn presenting_pose(ball: &Vector3<f64>, ball_in_ee: &Vector3<f64>, camera: &Vector3<f64>) -> Isometry3<f64> {
    let x = (camera - ball).normalize();
    let y = (-Vector3::z() + x * x.z).normalize();
    let z = x.cross(&y);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    let origin = ball - r * ball_in_ee;
    Isometry3::from_parts(
        Translation3::from(origin),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// The poses that show the marker to the nominal camera at each of
/// `cfg.ball_targets` that the arm can reach from `start` and keep clear
/// of the table, in the order it goes through them: the quickest such
/// tour that ends at the parking pose ([`tour::quickest`]), the moves
/// between places that earlier tours checked taken from `known`.
pub fn tour(
    knowledge: &Knowledge,
    cfg: &CalibrationConfig,
    start: Joints,
    known: &RefCell<tour::KnownMoves>,
) -> Vec<Joints> {
    let (w, h) = cfg.image_size;
    let camera = nominal_camera(knowledge.layout.table, w, h).position;
    let places: Vec<Vec<Joints>> = cfg
        .ball_targets
        .iter()
        .map(|target| {
            let pose = presenting_pose(target, &knowledge.marker_in_ee, &camera);
            tour::clear_solutions(&pose, knowledge.table_top_z, cfg.clearance)
        })
        .collect();
    let spec = TourSpec {
        table_z: knowledge.table_top_z,
        clearance: cfg.clearance,
        limits: &knowledge.limits,
        speed_fraction: cfg.speed_fraction,
        known: Some(known),
    };
    tour::quickest(start, &places, &spec)
}

/// Shows the hand's marker to the camera at each of `cfg.ball_targets`,
/// measures, and fits the camera. Poses the arm cannot reach, or where the
/// marker is not wholly in view, are skipped. `known`: as for [`tour()`].
pub fn calibrate(
    runner: &mut Runner,
    knowledge: &Knowledge,
    cfg: &CalibrationConfig,
    known: &RefCell<tour::KnownMoves>,
) -> Result<Calibration> {
    let (w, h) = cfg.image_size;
    let radius = knowledge.marker_radius;
    let ball_in_ee = &knowledge.marker_in_ee;
    let nominal = nominal_camera(knowledge.layout.table, w, h);
    runner.fingers = FINGERS_OPEN;
    let mut observations = Vec::new();
    log::trace!("calibration tour from {:.4?}", runner.hold);
    for q in tour(knowledge, cfg, runner.hold, known) {
        runner.move_to(q, cfg.speed_fraction)?;
        runner.wait(cfg.settle_s)?;
        let q = runner.sense().q;
        let ball = (kinematics::forward(&q) * Point3::from(*ball_in_ee)).coords;
        let Some(expected) = nominal.sphere_centroid(&ball, radius) else {
            continue;
        };
        let expected_area = nominal.sphere_area(&ball, radius);
        let search_px = cfg.search_radius_px * w as f64 / 640.0;
        // Only the window the search can reach is read out: the search, the
        // silhouette's radius (up to the area's upper bound) and a margin.
        let half = search_px + (cfg.area_ratio.1 * expected_area / std::f64::consts::PI).sqrt() + 4.0;
        let Some(window) = Window::around(expected, half, (w, h), cfg.detector.search_stride) else {
            continue;
        };
        let image = runner.capture_window(w, h, window)?;
        // Every yellow blob (the table-top detector expects balls on the
        // table): the held ball is the one nearest where the nominal camera
        // would see it, a whole ball's silhouette, no farther from there
        // than the mount's tolerance allows.
        let whole = |b: &crate::brain::vision::blobs::Blob| {
            let ratio = b.area as f64 / expected_area;
            ratio >= cfg.area_ratio.0
                && ratio <= cfg.area_ratio.1
                && !b.touches_border(w, h)
                && b.inertia_ratio() >= cfg.detector.min_inertia_ratio
        };
        let distance = |b: &crate::brain::vision::blobs::Blob| {
            (b.centroid[0] - expected[0]).hypot(b.centroid[1] - expected[1])
        };
        let blob = ball_coloured_blobs(&image, &cfg.detector)
            .iter()
            // Cut by the window's edge: not whole in the window.
            .filter(|b| !b.touches_border(window.width, window.height))
            .map(|b| b.shifted(window.x, window.y))
            .filter(whole)
            .filter(|b| distance(b) <= search_px)
            .min_by(|a, b| distance(a).total_cmp(&distance(b)));
        let Some(blob) = blob else { continue };
        let area_ratio = blob.area as f64 / expected_area;
        observations.push(Sighting {
            q,
            ball: ball.into(),
            centroid: blob.centroid,
            area_ratio,
        });
    }
    if observations.len() < cfg.min_poses {
        return Err(Error::CalibrationFailed {
            seen: observations.len(),
            needed: cfg.min_poses,
        });
    }
    let (camera, rms_px) = solve(&observations, radius, &nominal);
    Ok(Calibration {
        camera,
        rms_px,
        poses_used: observations.len(),
        observations,
    })
}

/// The camera with its pose moved by `x` = (δposition, rotation vector in
/// the camera's own frame) from `base`.
fn perturbed(base: &PinholeCamera, x: &[f64; 6]) -> PinholeCamera {
    let mut c = base.clone();
    c.position = base.position + Vector3::new(x[0], x[1], x[2]);
    c.rotation = base.rotation * Rotation3::new(Vector3::new(x[3], x[4], x[5])).into_inner();
    c
}

/// Reprojection residuals (px) of `camera` on the observations.
fn residuals(camera: &PinholeCamera, obs: &[Sighting], radius: f64) -> DVector<f64> {
    let mut r = DVector::zeros(2 * obs.len());
    for (i, o) in obs.iter().enumerate() {
        // A point behind the camera cannot arise near the nominal pose; a
        // large residual keeps the solver away.
        let uv = camera
            .sphere_centroid(&Vector3::from(o.ball), radius)
            .unwrap_or([1e6, 1e6]);
        r[2 * i] = uv[0] - o.centroid[0];
        r[2 * i + 1] = uv[1] - o.centroid[1];
    }
    r
}

/// Levenberg–Marquardt on the reprojection error, from `initial`; returns
/// the camera and the RMS residual (px per coordinate pair).
pub fn solve(obs: &[Sighting], radius: f64, initial: &PinholeCamera) -> (PinholeCamera, f64) {
    let mut camera = initial.clone();
    let mut r = residuals(&camera, obs, radius);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    for _ in 0..100 {
        // Jacobian by central differences about the current pose.
        let mut j = DMatrix::zeros(r.len(), 6);
        for k in 0..6 {
            let h = if k < 3 { 1e-6 } else { 1e-7 };
            let mut xp = [0.0; 6];
            xp[k] = h;
            let mut xm = [0.0; 6];
            xm[k] = -h;
            let d = (residuals(&perturbed(&camera, &xp), obs, radius)
                - residuals(&perturbed(&camera, &xm), obs, radius))
                / (2.0 * h);
            j.set_column(k, &d);
        }
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut improved = false;
        for _ in 0..20 {
            let mut a = jtj.clone();
            for k in 0..6 {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let x = [step[0], step[1], step[2], step[3], step[4], step[5]];
            let candidate = perturbed(&camera, &x);
            let rc = residuals(&candidate, obs, radius);
            let c = rc.norm_squared();
            if c < cost {
                let small = step.norm() < 1e-12;
                camera = candidate;
                r = rc;
                cost = c;
                lambda = (lambda * 0.1).max(1e-12);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    // Keep the rotation orthonormal to rounding.
    camera.rotation = Rotation3::from_matrix(&camera.rotation).into_inner();
    let rms = (cost / obs.len().max(1) as f64).sqrt();
    (camera, rms)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brain::clearance;
    use crate::brain::control::Trajectory;
    use crate::brain::knowledge::PARK_POSE;

    /// Seconds of the moves through `poses` from `start`, and of the move
    /// from the last to the parking pose.
    fn timed(start: Joints, poses: &[Joints], k: &Knowledge, cfg: &CalibrationConfig) -> (f64, f64) {
        let time = |a: Joints, b: Joints| {
            Trajectory::fastest(a, b, &k.limits, cfg.speed_fraction)
                .unwrap()
                .duration
        };
        let mut at = start;
        let mut moves = 0.0;
        for q in poses {
            moves += time(at, *q);
            at = *q;
        }
        (moves, time(at, PARK_POSE))
    }

    /// The tour as chosen before session 24, over the same solutions: at
    /// each place the clear one nearest the last pose.
    fn nearest_the_last(k: &Knowledge, cfg: &CalibrationConfig, start: Joints) -> Vec<Joints> {
        let camera = nominal_camera(k.layout.table, cfg.image_size.0, cfg.image_size.1).position;
        let mut at = start;
        let mut poses = Vec::new();
        for target in &cfg.ball_targets {
            let pose = presenting_pose(target, &k.marker_in_ee, &camera);
            let nearest = tour::clear_solutions(&pose, k.table_top_z, cfg.clearance)
                .iter()
                .map(|q| tour::nearest_turn(q, &at))
                .filter(|q| clearance::move_is_clear(&at, q, k.table_top_z, cfg.clearance))
                .min_by(|a, b| distance(a, &at).total_cmp(&distance(b, &at)));
            if let Some(q) = nearest {
                poses.push(q);
                at = q;
            }
        }
        poses
    }

    fn distance(a: &Joints, b: &Joints) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
    }

    /// The calibration's tour on either table, from the upright pose the
    /// arm starts in, as the encoders read it (within 1e-4 rad): every pose
    /// shows the marker where planned, every move and the move to park
    /// after it keeps the arm clear of the balls, the tour and the way home
    /// take no longer than the nearest-the-last tour's, and the way home
    /// takes at most 1 s (the nearest-the-last tour, its first solution
    /// found from the start, at times ended a turn of joints 1 and 6 away,
    /// and the first reach took 2.4 s).
    #[test]
    fn the_calibration_tour_is_quick_clear_and_ends_near_the_pick() {
        let cfg = CalibrationConfig::default();
        let h = std::f64::consts::FRAC_PI_2;
        let upright = [0.0, -h, 0.0, -h, 0.0, 0.0];
        let starts = [
            [0.0; 6],
            [1e-4; 6],
            [-1e-4; 6],
            [1e-4, -1e-4, 1e-4, -1e-4, 1e-4, -1e-4],
        ]
        .map(|d| -> Joints { std::array::from_fn(|i| upright[i] + d[i]) });
        for table in [crate::layout::Table::Seed, crate::layout::Table::Regulation] {
            let layout = crate::layout::Layout::new(table, crate::layout::Rack::Ten);
            let k = Knowledge::for_layout(crate::plant::BallKind::Seed, layout).unwrap();
            let camera = nominal_camera(table, cfg.image_size.0, cfg.image_size.1).position;
            let known = RefCell::new(tour::KnownMoves::default());
            for start in starts {
                let poses = tour(&k, &cfg, start, &known);
                let alone = tour(&k, &cfg, start, &RefCell::default());
                assert_eq!(poses, alone, "{table:?}: the known moves changed the tour");
                assert!(poses.len() > cfg.min_poses, "only {} poses", poses.len());
                let mut at = start;
                for q in &poses {
                    assert!(clearance::move_is_clear(&at, q, k.table_top_z, cfg.clearance));
                    let shown = cfg.ball_targets.iter().any(|t| {
                        let pose = presenting_pose(t, &k.marker_in_ee, &camera);
                        let ee = kinematics::forward(q);
                        (ee.translation.vector - pose.translation.vector).norm() < 1e-6
                            && ee.rotation.angle_to(&pose.rotation) < 1e-6
                    });
                    assert!(shown, "{q:?} shows no target");
                    at = *q;
                }
                assert!(clearance::move_is_clear(
                    &at,
                    &PARK_POSE,
                    k.table_top_z,
                    cfg.clearance
                ));
                let (moves, home) = timed(start, &poses, &k, &cfg);
                let greedy = nearest_the_last(&k, &cfg, start);
                let (g_moves, g_home) = timed(start, &greedy, &k, &cfg);
                eprintln!(
                    "{table:?}: {} poses, moves {moves:.3} s, home {home:.3} s; nearest the last {} poses, {g_moves:.3} s, {g_home:.3} s",
                    poses.len(),
                    greedy.len()
                );
                assert!(poses.len() >= greedy.len());
                assert!(moves + home <= g_moves + g_home + 1e-9);
                assert!(home <= 1.0, "{table:?}: the tour ends at {at:?}");
            }
            // The four starts' tours weighed the same moves between places.
            let after_one = {
                let one = RefCell::new(tour::KnownMoves::default());
                tour(&k, &cfg, starts[0], &one);
                one.borrow().len()
            };
            assert!(after_one > 0);
            assert_eq!(known.borrow().len(), after_one, "{table:?}: the known moves grew");
        }
    }
}
