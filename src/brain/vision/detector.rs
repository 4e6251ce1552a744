//! The ball detector: HSV threshold, connected components, shape filters,
//! sub-pixel centroid, then back-projection to the table through the
//! camera model. Pure Rust; this is the robot's perception and it sees
//! nothing but the image and the camera's calibration.

use super::blobs::{Blob, sparse_components};
use super::camera::PinholeCamera;
use super::hsv::{ColourTable, HsvRange};
use image::RgbImage;
use nalgebra::Vector3;
use serde::Serialize;

/// Every threshold of the detector, in one place.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DetectorConfig {
    /// Ball colour (OpenCV HSV: H 0..180). The balls are yellow (H ≈ 24);
    /// cups are red (H ≈ 0), the table green (H ≈ 70), the robot grey.
    pub colour: HsvRange,
    /// Blob area limits in pixels.
    pub min_area: u32,
    pub max_area: u32,
    /// Minimum minor/major axis ratio of the blob's inertia ellipse.
    pub min_inertia_ratio: f64,
    /// Accepted range of area / (area of the moment-equivalent ellipse).
    pub fill_ratio: (f64, f64),
    /// Accepted range of measured area / area a whole ball would cover at the
    /// located position: a ball partly hidden (by the arm, the image edge)
    /// is reported as not found rather than placed wrongly.
    pub expected_area_ratio: (f64, f64),
    /// Colour of what lies around a ball on the table (the green top).
    pub background: HsvRange,
    /// Minimum share of table-coloured pixels on two rings around the ball
    /// (at 1.35 and 1.7 silhouette radii). Anything that hides part of a
    /// ball also crosses these rings, so a partly hidden ball is reported as
    /// not found instead of being located from the visible part.
    pub min_clear_surround: f64,
    /// The table top's extent, `[x_min, x_max, y_min, y_max]` (m), where
    /// known: ring points beyond it see the floor past the table's edge,
    /// which hides nothing, and are not counted (a ball the ball boy put
    /// 3 cm from the edge of a narrow table is otherwise "occluded").
    pub table_top: Option<[f64; 4]>,
    /// Spacing of the search grid in pixels: blobs narrower than this may be
    /// missed (a ball is at least 6 px across at 320 x 240).
    pub search_stride: u32,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        DetectorConfig {
            colour: HsvRange {
                lower: [15, 120, 60],
                upper: [35, 255, 255],
            },
            min_area: 8,
            max_area: 20_000,
            min_inertia_ratio: 0.8,
            fill_ratio: (0.9, 1.1),
            expected_area_ratio: (0.85, 1.2),
            background: HsvRange {
                lower: [50, 80, 20],
                upper: [95, 255, 255],
            },
            min_clear_surround: 0.95,
            table_top: None,
            search_stride: 2,
        }
    }
}

/// A ball found in an image.
#[derive(Debug, Clone, Serialize)]
pub struct Detection {
    pub blob: Blob,
    /// Ball centre in the world (m).
    pub position: [f64; 3],
    /// Measured over expected silhouette area.
    pub area_ratio: f64,
}

/// Why a blob was not taken for a ball.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rejection {
    Area,
    Shape,
    Border,
    /// Partly hidden: smaller than a whole ball at that spot.
    Occluded,
    OffTable,
}

/// Detector output: the balls, and the blobs set aside with the reason.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Detections {
    pub balls: Vec<Detection>,
    pub rejected: Vec<(Blob, Rejection)>,
}

/// Finds balls of `radius` resting on the plane z = `table_z` in `img`.
pub fn detect_balls(
    img: &RgbImage,
    camera: &PinholeCamera,
    radius: f64,
    table_z: f64,
    cfg: &DetectorConfig,
) -> Detections {
    let mut out = Detections::default();
    for blob in ball_coloured_blobs(img, cfg) {
        match judge(&blob, img, camera, radius, table_z, cfg) {
            Ok(d) => out.balls.push(d),
            Err(r) => out.rejected.push((blob, r)),
        }
    }
    // Deterministic order: left to right, then top to bottom.
    out.balls.sort_by(|a, b| {
        a.blob.centroid[0]
            .total_cmp(&b.blob.centroid[0])
            .then(a.blob.centroid[1].total_cmp(&b.blob.centroid[1]))
    });
    out
}

/// Every blob of the balls' colour in `img`, whatever its size or shape
/// (for a ball in the air or in the hand, which the table-top checks of
/// [`detect_balls`] set aside).
pub fn ball_coloured_blobs(img: &RgbImage, cfg: &DetectorConfig) -> Vec<Blob> {
    // Balls are several pixels across at any supported resolution, so a
    // search grid of `stride` finds them all without thresholding every pixel.
    let stride = cfg.search_stride.max(1);
    let (w, raw) = (img.width() as usize, img.as_raw());
    let table = ColourTable::for_range(&cfg.colour);
    let inside = |x: u32, y: u32| {
        let i = 3 * (y as usize * w + x as usize);
        table.contains(raw[i], raw[i + 1], raw[i + 2])
    };
    sparse_components(img.width(), img.height(), stride, inside)
}

fn judge(
    blob: &Blob,
    img: &RgbImage,
    camera: &PinholeCamera,
    radius: f64,
    table_z: f64,
    cfg: &DetectorConfig,
) -> Result<Detection, Rejection> {
    if blob.area < cfg.min_area || blob.area > cfg.max_area {
        return Err(Rejection::Area);
    }
    if blob.touches_border(img.width(), img.height()) {
        return Err(Rejection::Border);
    }
    let fill = blob.fill_ratio();
    if blob.inertia_ratio() < cfg.min_inertia_ratio || fill < cfg.fill_ratio.0 || fill > cfg.fill_ratio.1 {
        return Err(Rejection::Shape);
    }
    let p = camera
        .locate_sphere(blob.centroid, radius, table_z + radius)
        .map_err(|_| Rejection::OffTable)?;
    let ratio = blob.area as f64 / camera.sphere_area(&p, radius);
    if ratio < cfg.expected_area_ratio.0 {
        return Err(Rejection::Occluded);
    }
    if ratio > cfg.expected_area_ratio.1 {
        return Err(Rejection::Area);
    }
    let surround = Surround {
        area: camera.sphere_area(&p, radius),
        camera,
        table_z,
        cfg,
    };
    if surround.clear_share(img, blob.centroid) < cfg.min_clear_surround {
        return Err(Rejection::Occluded);
    }
    Ok(Detection {
        blob: blob.clone(),
        position: Vector3::into(p),
        area_ratio: ratio,
    })
}

/// The rings around a ball's silhouette that must show the table.
struct Surround<'a> {
    /// The whole ball's silhouette area (px).
    area: f64,
    camera: &'a PinholeCamera,
    table_z: f64,
    cfg: &'a DetectorConfig,
}

impl Surround<'_> {
    /// Share of background-coloured pixels on two rings around `centre`,
    /// of those that lie on the table top (all, where its extent is not
    /// known).
    fn clear_share(&self, img: &RgbImage, centre: [f64; 2]) -> f64 {
        let r = (self.area / std::f64::consts::PI).sqrt();
        let (mut clear, mut total) = (0u32, 0u32);
        for factor in [1.35, 1.7] {
            let n = 48;
            for k in 0..n {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let (x, y) = (centre[0] + factor * r * a.cos(), centre[1] + factor * r * a.sin());
                if !self.on_table([x, y]) {
                    continue;
                }
                total += 1;
                if x < 0.0 || y < 0.0 || x >= img.width() as f64 || y >= img.height() as f64 {
                    continue;
                }
                let p = img.get_pixel(x as u32, y as u32);
                if self
                    .cfg
                    .background
                    .contains(super::hsv::rgb_to_hsv(p[0], p[1], p[2]))
                {
                    clear += 1;
                }
            }
        }
        if total == 0 {
            return 0.0;
        }
        clear as f64 / total as f64
    }

    /// Whether pixel `uv` images a point of the table top.
    fn on_table(&self, uv: [f64; 2]) -> bool {
        let Some([x0, x1, y0, y1]) = self.cfg.table_top else {
            return true;
        };
        self.camera
            .back_project(uv, self.table_z)
            .is_some_and(|p| (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y))
    }
}

/// Draws a red circle around each detected ball (as in the seed's Figure 3).
pub fn annotate(img: &RgbImage, dets: &Detections) -> RgbImage {
    let mut out = img.clone();
    let red = image::Rgb([230, 20, 20]);
    for d in &dets.balls {
        let [cx, cy] = d.blob.centroid;
        let r = (d.blob.area as f64 / std::f64::consts::PI).sqrt() + 3.0;
        let steps = (2.0 * std::f64::consts::PI * r * 2.0).ceil() as usize;
        for k in 0..steps {
            let a = k as f64 / steps as f64 * std::f64::consts::TAU;
            for dr in [0.0, 0.7] {
                let (x, y) = (cx + (r + dr) * a.cos(), cy + (r + dr) * a.sin());
                if x >= 0.0 && y >= 0.0 && (x as u32) < out.width() && (y as u32) < out.height() {
                    out.put_pixel(x as u32, y as u32, red);
                }
            }
        }
    }
    out
}
