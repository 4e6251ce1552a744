//! Evaluating the detectors against ground truth (`beerpong detect`,
//! `detect-eval`, the cup figures): the world renders, the brain's detectors
//! run with the true camera (so that the figures measure the detectors
//! alone, not the calibration), and the simulator's truth scores them.

use crate::brain::perception::{CameraFrame, locate, locate_cups};
use crate::brain::vision::{CupConfig, DetectedCup, Detections, DetectorConfig, PinholeCamera};
use crate::error::{Error, Result};
use crate::io::Body;
use crate::plant::{BallKind, Scene};
use crate::world::World;
use nalgebra::Vector3;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Pairs each true position with the nearest unused detection within
/// `radius` (in the order of `truths`); also returns how many detections
/// are left over (false positives).
fn score(truths: &[Vector3<f64>], found: &[Vector3<f64>], radius: f64) -> (Vec<TruthMatch>, usize) {
    let mut used = vec![false; found.len()];
    let matches = truths
        .iter()
        .map(|t| {
            let best = found
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, d)| (k, (d - t).norm()))
                .filter(|(_, e)| *e < radius)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((k, _)) = best {
                used[k] = true;
            }
            TruthMatch {
                truth: (*t).into(),
                detected: best.map(|(k, _)| found[k].into()),
                error_mm: best.map(|(_, e)| e * 1e3),
            }
        })
        .collect();
    (matches, used.iter().filter(|u| !**u).count())
}

/// Places the balls for `seed`, looks, and runs `detect` on the frame with
/// the table top's height; returns the frame, the result and its time (ms).
fn look<T>(
    world: &mut World,
    seed: u64,
    width: u32,
    height: u32,
    detect: impl FnOnce(&CameraFrame, f64) -> T,
) -> Result<(CameraFrame, T, f64)> {
    world.set_up(seed)?;
    let frame = capture_true(world, width, height)?;
    let table_z = table_top_z(world.truth());
    let t = Instant::now();
    let found = detect(&frame, table_z);
    let ms = t.elapsed().as_secs_f64() * 1e3;
    Ok((frame, found, ms))
}

/// One ball or cup in a detection report.
#[derive(Debug, Clone, Serialize)]
pub struct TruthMatch {
    /// Ground truth, from the simulator (for this report only).
    #[serde(rename = "true")]
    pub truth: [f64; 3],
    pub detected: Option<[f64; 3]>,
    pub error_mm: Option<f64>,
}

/// One ball in a detection report.
pub type BallReport = TruthMatch;

/// The `beerpong detect` report.
#[derive(Debug, Clone, Serialize)]
pub struct DetectReport {
    pub seed: u64,
    /// The world's parameters drawn for this seed (absent when nominal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<crate::world::uncertainty::WorldDraw>,
    pub width: u32,
    pub height: u32,
    pub balls: Vec<BallReport>,
    pub false_positives: usize,
    pub render_ms: f64,
    pub detect_ms: f64,
}

impl DetectReport {
    /// The text report of `beerpong detect`: a line per ball, then the totals.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for (i, b) in self.balls.iter().enumerate() {
            let t = b.truth;
            s.push_str(&match (b.detected, b.error_mm) {
                (Some(d), Some(e)) => format!(
                    "ball {i}: true ({:.4}, {:.4}, {:.4}) detected ({:.4}, {:.4}, {:.4}) error {e:.3} mm\n",
                    t[0], t[1], t[2], d[0], d[1], d[2]
                ),
                _ => format!(
                    "ball {i}: true ({:.4}, {:.4}, {:.4}) not found\n",
                    t[0], t[1], t[2]
                ),
            });
        }
        s.push_str(&format!(
            "false positives {}, render {:.1} ms, detect {:.2} ms\n",
            self.false_positives, self.render_ms, self.detect_ms
        ));
        s
    }
}

/// A detection farther than this from every ball counts as a false positive.
pub const MATCH_RADIUS_M: f64 = 0.02;

/// Places the balls for `seed`, looks, detects, and scores against ground truth.
pub fn detect_report(
    world: &mut World,
    seed: u64,
    width: u32,
    height: u32,
    cfg: &DetectorConfig,
) -> Result<(DetectReport, CameraFrame, Detections)> {
    let kind = world.ball_kind();
    let (frame, dets, detect_ms) = look(world, seed, width, height, |frame, table_z| {
        locate(frame, kind, table_z, cfg)
    })?;
    let scene = world.truth();
    // Evaluation with ground truth.
    let truths: Vec<_> = (0..crate::plant::NUM_BALLS)
        .map(|i| scene.true_ball_position(i))
        .collect();
    let found: Vec<_> = dets.balls.iter().map(|d| Vector3::from(d.position)).collect();
    let (balls, false_positives) = score(&truths, &found, MATCH_RADIUS_M);
    let report = DetectReport {
        world: scene.drawn.clone(),
        seed,
        width,
        height,
        balls,
        false_positives,
        render_ms: frame.render_ms,
        detect_ms,
    };
    Ok((report, frame, dets))
}

/// An overhead image with the true camera (for evaluating the detectors alone).
pub fn capture_true(world: &mut World, width: u32, height: u32) -> Result<CameraFrame> {
    let t = Instant::now();
    let image = world.capture(width, height)?;
    let render_ms = t.elapsed().as_secs_f64() * 1e3;
    let scene = world.truth();
    let camera = PinholeCamera::from_model(&scene.sim, scene.ids.overhead, width, height);
    Ok(CameraFrame {
        image,
        camera,
        render_ms,
    })
}

/// Height of the table top in the world (ground truth).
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
        let pick = |p: f64| percentile(&errors, p);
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

impl DetectSummary {
    /// The one-line text report of `beerpong detect-eval`.
    pub fn to_text(&self) -> String {
        format!(
            "{:?} ball, {}x{}, {} seeds: {}/{} balls found, {} false positives, error median {:.3} mm, p95 {:.3} mm, worst {:.3} mm; render {:.1} ms, detect {:.2} ms per frame\n",
            self.ball,
            self.width,
            self.height,
            self.seeds,
            self.found,
            self.balls,
            self.false_positives,
            self.median_error_mm,
            self.p95_error_mm,
            self.worst_error_mm,
            self.mean_render_ms,
            self.mean_detect_ms
        )
    }
}

/// Detector accuracy over `seeds` at `width` × `height`; with `dump`, each
/// frame and its ground truth are saved too. `on_done` sees each seed.
pub fn detect_eval(
    world: &mut World,
    seeds: std::ops::Range<u64>,
    (width, height): (u32, u32),
    cfg: &DetectorConfig,
    mut dump: Option<&mut FrameDump>,
    on_done: &mut dyn FnMut(u64),
) -> Result<DetectSummary> {
    let mut reports = Vec::new();
    for seed in seeds {
        let (report, frame, _) = detect_report(world, seed, width, height, cfg)?;
        if let Some(d) = dump.as_deref_mut() {
            d.add(world.truth(), &frame, seed)?;
        }
        reports.push(report);
        on_done(seed);
    }
    Ok(DetectSummary::from_reports(world.ball_kind(), &reports))
}

/// A folder of saved frames (`<ball>_<W>x<H>_<seed>.png`) and their ground
/// truth (`truth.jsonl`, one [`FrameTruth`] a line), for benches/.
pub struct FrameDump {
    dir: PathBuf,
    truth_lines: String,
}

impl FrameDump {
    /// Creates the folder (and its parents) if need be.
    pub fn create(dir: &Path) -> Result<FrameDump> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        Ok(FrameDump {
            dir: dir.to_path_buf(),
            truth_lines: String::new(),
        })
    }

    /// Saves a frame as PNG and keeps its ground truth for [`FrameDump::finish`].
    pub fn add(&mut self, scene: &Scene, frame: &CameraFrame, seed: u64) -> Result<()> {
        let (w, h) = frame.image.dimensions();
        let file = format!("{:?}_{w}x{h}_{seed:06}.png", scene.ball_kind).to_lowercase();
        crate::harness::images::save_png(&frame.image, &self.dir.join(&file))?;
        let truth = frame_truth(scene, frame, file, seed);
        let line = serde_json::to_string(&truth).map_err(|e| Error::Io {
            path: self.truth_path(),
            source: e.into(),
        })?;
        self.truth_lines.push_str(&line);
        self.truth_lines.push('\n');
        Ok(())
    }

    fn truth_path(&self) -> PathBuf {
        self.dir.join("truth.jsonl")
    }

    /// Writes `truth.jsonl`; returns its path.
    pub fn finish(self) -> Result<PathBuf> {
        let path = self.truth_path();
        std::fs::write(&path, &self.truth_lines).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        Ok(path)
    }
}

/// The `p`-quantile (0..=1, nearest rank) of sorted values; NaN if none.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        f64::NAN
    } else {
        sorted[((sorted.len() - 1) as f64 * p).round() as usize]
    }
}

/// The cup detector on one frame against ground truth.
#[derive(Debug, Clone, Serialize)]
pub struct CupsReport {
    pub seed: u64,
    pub width: u32,
    pub height: u32,
    /// One per cup of the scene, in the scene's order (0 = apex); the truth
    /// is the cup's rim site.
    pub cups: Vec<TruthMatch>,
    /// Detections farther than [`CUP_MATCH_RADIUS_M`] from every cup's rim centre.
    pub false_positives: usize,
    pub render_ms: f64,
    pub detect_ms: f64,
}

/// A cup detection farther than this from every rim centre (half a rim
/// radius) counts as a false positive.
pub const CUP_MATCH_RADIUS_M: f64 = 0.02;

/// Places the balls for `seed` (they may be in view), looks, detects the
/// cups of the nominal size on the table top, and scores the rim
/// centres against the cups' rim sites (ground truth, for evaluation only).
pub fn cup_report(
    world: &mut World,
    seed: u64,
    width: u32,
    height: u32,
    cfg: &CupConfig,
) -> Result<(CupsReport, CameraFrame, Vec<DetectedCup>)> {
    let cup = world.truth().layout.table.cup();
    let (frame, found, detect_ms) = look(world, seed, width, height, |frame, table_z| {
        locate_cups(frame, &cup, table_z, cfg)
    })?;
    let scene = world.truth();
    // Evaluation with ground truth.
    let truths: Vec<_> = scene
        .ids
        .cups
        .iter()
        .map(|c| scene.sim.site_pose(c.rim).translation.vector)
        .collect();
    let centres: Vec<_> = found.iter().map(|c| c.rim_centre).collect();
    let (cups, false_positives) = score(&truths, &centres, CUP_MATCH_RADIUS_M);
    let report = CupsReport {
        seed,
        width,
        height,
        cups,
        false_positives,
        render_ms: frame.render_ms,
        detect_ms,
    };
    Ok((report, frame, found))
}

/// The cup detector over many frames.
#[derive(Debug, Clone, Serialize)]
pub struct CupSummary {
    pub frames: usize,
    pub cups: usize,
    pub found: usize,
    pub false_positives: usize,
    pub median_error_mm: f64,
    pub worst_error_mm: f64,
    /// Median over the frames (the colour table's one-off build stays out).
    pub median_detect_ms: f64,
}

impl CupSummary {
    pub fn from_reports(reports: &[CupsReport]) -> CupSummary {
        let mut errors: Vec<f64> = reports
            .iter()
            .flat_map(|r| r.cups.iter().filter_map(|c| c.error_mm))
            .collect();
        errors.sort_by(f64::total_cmp);
        let mut times: Vec<f64> = reports.iter().map(|r| r.detect_ms).collect();
        times.sort_by(f64::total_cmp);
        CupSummary {
            frames: reports.len(),
            cups: reports.iter().map(|r| r.cups.len()).sum(),
            found: errors.len(),
            false_positives: reports.iter().map(|r| r.false_positives).sum(),
            median_error_mm: percentile(&errors, 0.5),
            worst_error_mm: percentile(&errors, 1.0),
            median_detect_ms: percentile(&times, 0.5),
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
    let truths: Vec<_> = (0..crate::plant::NUM_BALLS)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> DetectReport {
        DetectReport {
            world: None,
            seed: 4,
            width: 640,
            height: 480,
            balls: vec![
                BallReport {
                    truth: [0.1, -0.2, 0.025],
                    detected: Some([0.1004, -0.2, 0.025]),
                    error_mm: Some(0.4),
                },
                BallReport {
                    truth: [0.3, 0.2, 0.025],
                    detected: None,
                    error_mm: None,
                },
            ],
            false_positives: 1,
            render_ms: 3.5,
            detect_ms: 1.5,
        }
    }

    #[test]
    fn detect_text_reports() {
        assert_eq!(
            report().to_text(),
            "ball 0: true (0.1000, -0.2000, 0.0250) detected (0.1004, -0.2000, 0.0250) error 0.400 mm\n\
             ball 1: true (0.3000, 0.2000, 0.0250) not found\n\
             false positives 1, render 3.5 ms, detect 1.50 ms\n"
        );
        let s = DetectSummary::from_reports(BallKind::Seed, &[report(), report()]);
        assert_eq!(
            s.to_text(),
            "Seed ball, 640x480, 2 seeds: 2/4 balls found, 2 false positives, error median 0.400 mm, \
             p95 0.400 mm, worst 0.400 mm; render 3.5 ms, detect 1.50 ms per frame\n"
        );
    }
}
