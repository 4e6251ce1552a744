//! Looking at the table: the overhead camera (a sensor, rendered from the
//! world) and the ball detector (the brain, which sees only the image and
//! the camera's calibration). [`detect_report`] adds the simulator's ground
//! truth for evaluation only; nothing here feeds it back to the detector.

use crate::error::Result;
use crate::mujoco::Renderer;
use crate::placement::{self, PlacementConfig};
use crate::scene::{BallKind, Scene};
use crate::vision::{Detections, DetectorConfig, PinholeCamera, detect_balls};
use image::RgbImage;
use serde::Serialize;
use std::time::Instant;

/// What the overhead camera delivers: an image and its calibration.
pub struct CameraFrame {
    pub image: RgbImage,
    pub camera: PinholeCamera,
    pub render_ms: f64,
}

/// Sensor: renders the overhead camera at `width` × `height`.
pub fn capture(scene: &Scene, renderer: &mut Renderer, width: u32, height: u32) -> Result<CameraFrame> {
    let t = Instant::now();
    let (image, _) = renderer.render(&scene.sim, scene.ids.overhead, width, height, false)?;
    let render_ms = t.elapsed().as_secs_f64() * 1e3;
    let camera = PinholeCamera::from_model(&scene.sim, scene.ids.overhead, width, height);
    Ok(CameraFrame {
        image,
        camera,
        render_ms,
    })
}

/// Brain: locates balls of the known radius on the known table top.
pub fn locate(frame: &CameraFrame, ball: BallKind, table_z: f64, cfg: &DetectorConfig) -> Detections {
    detect_balls(&frame.image, &frame.camera, ball.radius(), table_z, cfg)
}

/// One ball in a detection report.
#[derive(Debug, Clone, Serialize)]
pub struct BallReport {
    /// Ground truth, from the simulator (for this report only).
    #[serde(rename = "true")]
    pub truth: [f64; 3],
    pub detected: Option<[f64; 3]>,
    pub error_mm: Option<f64>,
}

/// The `beerpong detect` report.
#[derive(Debug, Clone, Serialize)]
pub struct DetectReport {
    pub seed: u64,
    pub width: u32,
    pub height: u32,
    pub balls: Vec<BallReport>,
    pub false_positives: usize,
    pub render_ms: f64,
    pub detect_ms: f64,
}

/// A detection farther than this from every ball counts as a false positive.
pub const MATCH_RADIUS_M: f64 = 0.02;

/// Places the balls for `seed`, looks, detects, and scores against ground truth.
pub fn detect_report(
    scene: &mut Scene,
    renderer: &mut Renderer,
    seed: u64,
    width: u32,
    height: u32,
    cfg: &DetectorConfig,
) -> Result<(DetectReport, CameraFrame, Detections)> {
    placement::set_up(scene, seed, &PlacementConfig::default())?;
    let frame = capture(scene, renderer, width, height)?;
    let table_z = table_top_z(scene);
    let t = Instant::now();
    let dets = locate(&frame, scene.ball_kind, table_z, cfg);
    let detect_ms = t.elapsed().as_secs_f64() * 1e3;
    // Evaluation with ground truth.
    let truths: Vec<_> = (0..crate::scene::NUM_BALLS)
        .map(|i| scene.true_ball_position(i))
        .collect();
    let mut used = vec![false; dets.balls.len()];
    let balls = truths
        .iter()
        .map(|t| {
            let best = dets
                .balls
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, d)| (k, (nalgebra::Vector3::from(d.position) - t).norm()))
                .filter(|(_, e)| *e < MATCH_RADIUS_M)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((k, _)) = best {
                used[k] = true;
            }
            BallReport {
                truth: (*t).into(),
                detected: best.map(|(k, _)| dets.balls[k].position),
                error_mm: best.map(|(_, e)| e * 1e3),
            }
        })
        .collect();
    let report = DetectReport {
        seed,
        width,
        height,
        balls,
        false_positives: used.iter().filter(|u| !**u).count(),
        render_ms: frame.render_ms,
        detect_ms,
    };
    Ok((report, frame, dets))
}

/// Height of the table top, from the static scene.
pub fn table_top_z(scene: &Scene) -> f64 {
    let top = scene.sim.geom_pose(scene.ids.table_top).translation.vector.z;
    top + scene.sim.model().geom_size(scene.ids.table_top)[2]
}

/// Accuracy of the detector over many seeds (`beerpong detect-eval`).
#[derive(Debug, Clone, Serialize)]
pub struct DetectSummary {
    pub ball: BallKind,
    pub width: u32,
    pub height: u32,
    pub seeds: usize,
    pub balls: usize,
    pub found: usize,
    pub false_positives: usize,
    pub median_error_mm: f64,
    pub p95_error_mm: f64,
    pub worst_error_mm: f64,
    pub mean_render_ms: f64,
    pub mean_detect_ms: f64,
}

impl DetectSummary {
    pub fn from_reports(ball: BallKind, reports: &[DetectReport]) -> DetectSummary {
        let mut errors: Vec<f64> = reports
            .iter()
            .flat_map(|r| r.balls.iter().filter_map(|b| b.error_mm))
            .collect();
        errors.sort_by(f64::total_cmp);
        let pick = |p: f64| {
            if errors.is_empty() {
                f64::NAN
            } else {
                errors[((errors.len() - 1) as f64 * p).round() as usize]
            }
        };
        let n = reports.len().max(1) as f64;
        DetectSummary {
            ball,
            width: reports.first().map_or(0, |r| r.width),
            height: reports.first().map_or(0, |r| r.height),
            seeds: reports.len(),
            balls: reports.iter().map(|r| r.balls.len()).sum(),
            found: errors.len(),
            false_positives: reports.iter().map(|r| r.false_positives).sum(),
            median_error_mm: pick(0.5),
            p95_error_mm: pick(0.95),
            worst_error_mm: pick(1.0),
            mean_render_ms: reports.iter().map(|r| r.render_ms).sum::<f64>() / n,
            mean_detect_ms: reports.iter().map(|r| r.detect_ms).sum::<f64>() / n,
        }
    }
}

/// Ground truth of one saved frame, for benchmarks against other detectors:
/// where each ball's silhouette centroid lies in the image.
#[derive(Debug, Clone, Serialize)]
pub struct FrameTruth {
    pub file: String,
    pub seed: u64,
    pub ball: BallKind,
    pub centroids_px: Vec<[f64; 2]>,
    pub areas_px: Vec<f64>,
}

/// Ground-truth silhouette centroids and areas of the balls in a frame.
pub fn frame_truth(scene: &Scene, frame: &CameraFrame, file: String, seed: u64) -> FrameTruth {
    let r = scene.ball_kind.radius();
    let truths: Vec<_> = (0..crate::scene::NUM_BALLS)
        .map(|i| scene.true_ball_position(i))
        .collect();
    FrameTruth {
        file,
        seed,
        ball: scene.ball_kind,
        centroids_px: truths
            .iter()
            .filter_map(|t| frame.camera.sphere_centroid(t, r))
            .collect(),
        areas_px: truths.iter().map(|t| frame.camera.sphere_area(t, r)).collect(),
    }
}
