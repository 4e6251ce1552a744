//! The cup detector: finds the cups in the overhead image and locates each
//! rim centre on the plane of the rims, from the image, the camera model and
//! the nominal cup dimensions ([`CupSpec`]) alone.
//!
//! Seen from above, a cup is red all over: the rim, the inside through the
//! opening and the part of its outer wall that faces the camera. Its outline
//! on the plane of the rims is therefore exact and simple: the convex hull
//! of the rim disc and of the foot's disc as the camera sees it there (the
//! central projection from the camera of the table plane onto the rim plane
//! is a homothety, so the foot stays a disc, shrunk and pulled towards the
//! camera's foot point). The cups of a rack overlap in the image and merge
//! into one red component; the red mask is then the union of their outlines
//! whatever hides what, and the component's boundary is made of pieces of
//! the individual outlines (the back row's rims, the apex cup's foot, the
//! holes between cups).
//!
//! Pipeline: red mask (HSV, colour table) → connected components → boundary
//! points (pixel edges between red and not red, moved to a fraction of a
//! pixel by unmixing the cup's red from the colour beyond) with their
//! normals, on the rim plane → Hough votes: each boundary point votes for
//! the cup centres whose outline passes through it with a normal near its
//! own (a fan of them) → peaks → least-squares
//! fit of the union of outlines to all boundary points (each point belongs
//! to the outline it is nearest) → checks: enough boundary on the cup's own
//! outline, no boundary inside it, its rim disc red.

use super::blobs::sparse_components_visit;
use super::camera::PinholeCamera;
use super::hsv::{ColourTable, HsvRange};
use image::RgbImage;
use nalgebra::{Matrix2, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

type V2 = Vector2<f64>;

/// The cups' nominal dimensions, as the rules give them (`layout`).
pub use crate::layout::CupSpec;

/// Every threshold of the cup detector. Lengths in pixels are measured at
/// each component's place in the image; "rim lengths" are multiples of the
/// circumference of a rim there, in pixels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CupConfig {
    /// Cup colour (OpenCV HSV; the hue wraps: red lies on both sides of 0).
    pub colour: HsvRange,
    /// The cups' colour in RGB up to brightness (the nominal cup's), for
    /// locating their edges to a fraction of a pixel.
    pub cup_rgb: [f64; 3],
    /// Spacing of the component search grid in pixels.
    pub search_stride: u32,
    /// Smallest component, as a share of a rim disc's area.
    pub min_area: f64,
    /// Radius in pixels of the window that estimates boundary normals.
    pub normal_radius: f64,
    /// Cell of the Hough accumulator on the rim plane (m).
    pub hough_cell: f64,
    /// Half-width (radians) of the fan of normals each boundary point votes
    /// along, around its estimated normal.
    pub normal_fan: f64,
    /// Boundary points whose normal lies within this angle (radians) of the
    /// outline's straight sides do not vote: which disc they belong to is
    /// uncertain.
    pub side_margin: f64,
    /// Least votes for a Hough peak, in rim lengths.
    pub min_votes: f64,
    /// Least distance between two cups' centres, as a share of the rim
    /// diameter (rims cannot overlap).
    pub min_separation: f64,
    /// Residuals beyond this many pixels are down-weighted (Huber)...
    pub huber_px: f64,
    /// ... and beyond this many they are ignored.
    pub outlier_px: f64,
    /// Gauss–Newton iterations of the fit.
    pub iterations: usize,
    /// Least boundary on a cup's own outline (within `huber_px`), in rim lengths.
    pub min_support: f64,
    /// Most boundary points more than `outlier_px` inside a cup's outline,
    /// as a share of its support.
    pub max_inside: f64,
    /// Least share of red samples on the rim disc.
    pub min_rim_fill: f64,
}

impl Default for CupConfig {
    fn default() -> Self {
        CupConfig {
            colour: HsvRange {
                lower: [170, 130, 40],
                upper: [14, 255, 255],
            },
            cup_rgb: [0.8, 0.08, 0.08],
            search_stride: 4,
            min_area: 0.5,
            normal_radius: 3.0,
            hough_cell: 0.002,
            normal_fan: 0.5,
            side_margin: 0.25,
            min_votes: 0.5,
            min_separation: 0.75,
            huber_px: 0.75,
            outlier_px: 3.0,
            iterations: 20,
            min_support: 0.15,
            max_inside: 0.1,
            min_rim_fill: 0.97,
        }
    }
}

/// A cup found in an image.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectedCup {
    /// Rim centre in the world (m), on the nominal rim plane.
    pub rim_centre: Vector3<f64>,
    /// The rim centre's image position (continuous pixel coordinates).
    pub pixel: [f64; 2],
    /// The rim's mean radius in the image (px).
    pub radius_px: f64,
}

/// A cup's outline on the rim plane as a function of its rim centre `c`:
/// the hull of the rim disc (c, `rim`) and of the foot's disc (`foot(c)`,
/// `foot_radius`).
struct Outline {
    /// The camera's foot point (x, y).
    camera: V2,
    /// Scale of the projection of the table plane onto the rim plane.
    scale: f64,
    rim: f64,
    foot_radius: f64,
}

impl Outline {
    fn new(camera: &PinholeCamera, spec: &CupSpec, table_z: f64) -> Option<Outline> {
        let above = camera.position.z - table_z;
        if above <= spec.height {
            return None;
        }
        let scale = (above - spec.height) / above;
        Some(Outline {
            camera: camera.position.xy(),
            scale,
            rim: spec.rim_radius,
            foot_radius: spec.base_radius * scale,
        })
    }

    fn foot(&self, c: V2) -> V2 {
        self.camera + (c - self.camera) * self.scale
    }

    /// Signed distance from `p` to the outline of the cup at `c`.
    fn distance(&self, c: V2, p: V2) -> f64 {
        hull_distance(p, c, self.rim, self.foot(c), self.foot_radius)
    }

    /// How far the rim disc reaches beyond the foot's disc in direction `u`
    /// (positive: the outline's boundary point with normal `u` is on the rim).
    fn rim_lead(&self, c: V2, u: V2) -> f64 {
        (1.0 - self.scale) * (c - self.camera).dot(&u) + self.rim - self.foot_radius
    }

    /// The centre whose outline passes through `p` with outward normal `u`,
    /// unless `u` is within `margin` radians of the outline's straight sides.
    fn centre_through(&self, p: V2, u: V2, margin: f64) -> Option<V2> {
        let lever = |c: V2| (1.0 - self.scale) * (c - self.camera).norm() * margin.sin();
        let on_rim = p - u * self.rim;
        if self.rim_lead(on_rim, u) > lever(on_rim) {
            return Some(on_rim);
        }
        let on_foot = self.camera + (p - u * self.foot_radius - self.camera) / self.scale;
        (self.rim_lead(on_foot, u) < -lever(on_foot)).then_some(on_foot)
    }
}

/// Signed distance from `p` to the convex hull of two discs.
fn hull_distance(p: V2, a: V2, ra: f64, b: V2, rb: f64) -> f64 {
    let ab = b - a;
    let h = ab.norm();
    if h <= (ra - rb).abs() + 1e-12 {
        // One disc holds the other.
        return if ra >= rb {
            (p - a).norm() - ra
        } else {
            (p - b).norm() - rb
        };
    }
    // Frame with a at the origin, b on +y, the hull symmetric in x.
    let ey = ab / h;
    let q = p - a;
    let (x, y) = ((q.x * ey.y - q.y * ey.x).abs(), q.dot(&ey));
    let sin = (ra - rb) / h;
    let cos = (1.0 - sin * sin).sqrt();
    let k = -sin * x + cos * y;
    if k < 0.0 {
        x.hypot(y) - ra
    } else if k > cos * h {
        x.hypot(y - h) - rb
    } else {
        x * cos + y * sin - ra
    }
}

/// A point of a red component's boundary.
struct Edge {
    /// On the rim plane (x, y).
    p: V2,
    /// Outward unit normal on the rim plane.
    normal: V2,
}

/// Finds cups of `spec` standing on the plane z = `table_z` in `img`, seen
/// by `camera` (whatever the caller believes the camera to be: the detector
/// reads nothing but the image and this model).
pub fn detect_cups(
    img: &RgbImage,
    camera: &PinholeCamera,
    spec: &CupSpec,
    table_z: f64,
    cfg: &CupConfig,
) -> Vec<DetectedCup> {
    let Some(outline) = Outline::new(camera, spec, table_z) else {
        return Vec::new();
    };
    let rim_z = table_z + spec.height;
    let (w, h) = img.dimensions();
    let raw = img.as_raw();
    let table = ColourTable::for_range(&cfg.colour);
    let inside = |x: u32, y: u32| {
        let i = 3 * (y as usize * w as usize + x as usize);
        table.contains(raw[i], raw[i + 1], raw[i + 2])
    };
    let mut pixels: Vec<Vec<(u32, u32)>> = Vec::new();
    let blobs = sparse_components_visit(w, h, cfg.search_stride, &inside, |k, x, y| {
        if k == pixels.len() {
            pixels.push(Vec::new());
        }
        pixels[k].push((x, y));
    });
    let mut cups = Vec::new();
    for (blob, pixels) in blobs.iter().zip(&pixels) {
        let Some(metres_per_px) = pixel_size(camera, blob.centroid, rim_z) else {
            continue;
        };
        let rim_px = spec.rim_radius / metres_per_px;
        if (blob.area as f64) < cfg.min_area * PI * rim_px * rim_px {
            continue;
        }
        let edges = boundary(pixels, img, &inside, camera, rim_z, cfg);
        let fit = Fit {
            outline: &outline,
            edges: &edges,
            px: metres_per_px,
            rim_length: TAU * rim_px,
            cfg,
        };
        let rim_red = |c: V2| rim_fill(c, spec.rim_radius, rim_z, camera, &inside);
        for c in fit.cups(&rim_red) {
            cups.push(detected(c, rim_z, spec.rim_radius, camera));
        }
    }
    cups.retain(|c| c.pixel[0].is_finite());
    // Deterministic order: left to right, then top to bottom.
    cups.sort_by(|a, b| {
        a.pixel[0]
            .total_cmp(&b.pixel[0])
            .then(a.pixel[1].total_cmp(&b.pixel[1]))
    });
    cups
}

/// Metres on the plane z = `plane_z` per image pixel near `uv`.
fn pixel_size(camera: &PinholeCamera, uv: [f64; 2], plane_z: f64) -> Option<f64> {
    let a = camera.back_project(uv, plane_z)?;
    let b = camera.back_project([uv[0] + 1.0, uv[1]], plane_z)?;
    let c = camera.back_project([uv[0], uv[1] + 1.0], plane_z)?;
    Some(((b - a).norm() * (c - a).norm()).sqrt())
}

/// The boundary points of a component: on each pixel edge between one of
/// its pixels and a 4-neighbour outside the mask (the image border is no
/// boundary), moved across the edge to where the colours put it, with the
/// normal of the mask around it; both taken to the rim plane.
fn boundary(
    pixels: &[(u32, u32)],
    img: &RgbImage,
    inside: &impl Fn(u32, u32) -> bool,
    camera: &PinholeCamera,
    rim_z: f64,
    cfg: &CupConfig,
) -> Vec<Edge> {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let within = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h;
    let red = |x: i64, y: i64| within(x, y) && inside(x as u32, y as u32);
    let colour = |x: i64, y: i64| {
        let p = img.get_pixel(x as u32, y as u32);
        Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64)
    };
    let cup = Vector3::from(cfg.cup_rgb);
    let mut edges = Vec::new();
    for &(x, y) in pixels {
        let (x, y) = (x as i64, y as i64);
        for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if !within(nx, ny) || red(nx, ny) {
                continue;
            }
            // Sub-pixel: how much of the pixels on either side of the edge
            // the cup covers, with the pixel one further out as the colour
            // beyond; the edge lies where the two coverages sum to one.
            let (ox, oy) = (nx + dx, ny + dy);
            let offset = if red(x - dx, y - dy) && within(ox, oy) && !red(ox, oy) {
                let beyond = colour(ox, oy);
                let covered = coverage(colour(x, y), cup, beyond) + coverage(colour(nx, ny), cup, beyond);
                (covered - 1.0).clamp(-1.0, 1.0)
            } else {
                0.0
            };
            let uv = [
                x as f64 + 0.5 + (0.5 + offset) * dx as f64,
                y as f64 + 0.5 + (0.5 + offset) * dy as f64,
            ];
            let n = inward_normal(&red, uv, cfg.normal_radius).unwrap_or([-dx as f64, -dy as f64]);
            edges.extend(on_plane(camera, uv, n, rim_z));
        }
    }
    edges
}

/// The unit inward normal of the mask at `uv`: towards the centroid of the
/// red pixels within `radius`.
fn inward_normal(red: &impl Fn(i64, i64) -> bool, uv: [f64; 2], radius: f64) -> Option<[f64; 2]> {
    let reach = radius.ceil() as i64;
    let (cx, cy) = (uv[0].floor() as i64, uv[1].floor() as i64);
    let mut n = [0.0, 0.0];
    for y in cy - reach..=cy + reach {
        for x in cx - reach..=cx + reach {
            let d = [x as f64 + 0.5 - uv[0], y as f64 + 0.5 - uv[1]];
            if d[0].hypot(d[1]) <= radius && red(x, y) {
                n = [n[0] + d[0], n[1] + d[1]];
            }
        }
    }
    let len = n[0].hypot(n[1]);
    (len > 1e-9).then(|| [n[0] / len, n[1] / len])
}

/// A boundary point at `uv` with inward image normal `n`, on the rim plane.
fn on_plane(camera: &PinholeCamera, uv: [f64; 2], n: [f64; 2], rim_z: f64) -> Option<Edge> {
    let at = |du: f64, dv: f64| {
        camera
            .back_project([uv[0] + du, uv[1] + dv], rim_z)
            .map(|p| p.xy())
    };
    let p = at(0.0, 0.0)?;
    let inward = at(0.5 * n[0], 0.5 * n[1])? - p;
    // Normals map through the inverse transpose: map the tangent instead.
    let tangent = at(-0.5 * n[1], 0.5 * n[0])? - p;
    let mut normal = V2::new(tangent.y, -tangent.x).normalize();
    if normal.dot(&inward) > 0.0 {
        normal = -normal;
    }
    Some(Edge { p, normal })
}

/// The share of a pixel of colour `x` covered by cup, when cup looks like
/// some multiple of `red` (its brightness varies with the light) and the
/// rest is `background`: least squares of x = a red + (1 − α) background.
fn coverage(x: Vector3<f64>, red: Vector3<f64>, background: Vector3<f64>) -> f64 {
    let m = nalgebra::Matrix3x2::from_columns(&[red, -background]);
    let ata = m.transpose() * m;
    match ata.try_inverse() {
        Some(inv) => (inv * m.transpose() * (x - background))[1].clamp(0.0, 1.0),
        None => 0.5,
    }
}

/// Share of red samples on the rim disc of a cup at `c`.
fn rim_fill(
    c: V2,
    radius: f64,
    rim_z: f64,
    camera: &PinholeCamera,
    inside: &impl Fn(u32, u32) -> bool,
) -> f64 {
    let (mut red, mut total) = (0u32, 0u32);
    for (r, n) in [(0.0, 1), (0.3, 8), (0.6, 16), (0.9, 24)] {
        for k in 0..n {
            let a = k as f64 / n as f64 * TAU;
            let p = Vector3::new(c.x + r * radius * a.cos(), c.y + r * radius * a.sin(), rim_z);
            total += 1;
            if let Some([u, v]) = camera.project(&p)
                && u >= 0.0
                && v >= 0.0
                && u < camera.width as f64
                && v < camera.height as f64
                && inside(u as u32, v as u32)
            {
                red += 1;
            }
        }
    }
    red as f64 / total as f64
}

fn detected(c: V2, rim_z: f64, radius: f64, camera: &PinholeCamera) -> DetectedCup {
    let rim_centre = Vector3::new(c.x, c.y, rim_z);
    let pixel = camera.project(&rim_centre).unwrap_or([f64::NAN; 2]);
    let radius_px = (0..8)
        .filter_map(|k| {
            let a = k as f64 / 8.0 * TAU;
            let q = camera.project(&(rim_centre + Vector3::new(a.cos(), a.sin(), 0.0) * radius))?;
            Some((q[0] - pixel[0]).hypot(q[1] - pixel[1]) / 8.0)
        })
        .sum();
    DetectedCup {
        rim_centre,
        pixel,
        radius_px,
    }
}

/// The cups of one red component.
struct Fit<'a> {
    outline: &'a Outline,
    edges: &'a [Edge],
    /// Metres per pixel here.
    px: f64,
    /// A rim's circumference here, in pixels.
    rim_length: f64,
    cfg: &'a CupConfig,
}

/// How one cup of a fit is explained by the boundary.
#[derive(Debug, Clone, Copy, Default)]
struct Support {
    /// Boundary points on its outline (this cup's outline the nearest).
    on: usize,
    /// Boundary points well inside its outline.
    inside: usize,
}

impl Fit<'_> {
    fn cups(&self, rim_red: &impl Fn(V2) -> f64) -> Vec<V2> {
        let mut cups = self.seeds();
        // Fit, drop the worst cup that fails a check, fit again.
        loop {
            self.refine(&mut cups);
            let support = self.support(&cups);
            let failing = (0..cups.len())
                .filter(|&k| {
                    let s = support[k];
                    let too_close = (0..cups.len()).any(|j| {
                        j != k
                            && (cups[j] - cups[k]).norm() < self.min_separation()
                            && (support[j].on, j) > (s.on, k)
                    });
                    too_close
                        || (s.on as f64) < self.cfg.min_support * self.rim_length
                        || s.inside as f64 > self.cfg.max_inside * s.on as f64
                        || rim_red(cups[k]) < self.cfg.min_rim_fill
                })
                .min_by_key(|&k| support[k].on);
            match failing {
                Some(k) => {
                    cups.remove(k);
                }
                None => return cups,
            }
        }
    }

    fn min_separation(&self) -> f64 {
        self.cfg.min_separation * 2.0 * self.outline.rim
    }

    /// Hough peaks: centres that many boundary points vote for.
    fn seeds(&self) -> Vec<V2> {
        // Each point votes along a fan of normals around its estimated one
        // (the estimate is good to some 10 degrees): for the rim, the votes
        // lie on an arc of radius `rim` around the point, and the arcs of a
        // rim's points all cross at its centre.
        let fan = self.cfg.normal_fan;
        let steps = (fan * self.outline.rim / (0.5 * self.cfg.hough_cell)).ceil() as i32;
        let mut votes: Vec<V2> = Vec::new();
        for e in self.edges {
            for k in -steps..=steps {
                let a = fan * k as f64 / steps.max(1) as f64;
                let (sin, cos) = a.sin_cos();
                let u = V2::new(
                    cos * e.normal.x - sin * e.normal.y,
                    sin * e.normal.x + cos * e.normal.y,
                );
                votes.extend(self.outline.centre_through(e.p, u, self.cfg.side_margin));
            }
        }
        if votes.is_empty() {
            return Vec::new();
        }
        let cell = self.cfg.hough_cell;
        let (mut lo, mut hi) = (votes[0], votes[0]);
        for v in &votes {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let (nx, ny) = (
            ((hi.x - lo.x) / cell) as usize + 3,
            ((hi.y - lo.y) / cell) as usize + 3,
        );
        if nx * ny > 1 << 22 {
            return Vec::new();
        }
        let cell_of = |v: &V2| {
            (
                ((v.x - lo.x) / cell) as usize + 1,
                ((v.y - lo.y) / cell) as usize + 1,
            )
        };
        // Per cell: the number of votes and the sum of their positions.
        let mut acc = vec![(0.0f64, V2::zeros()); nx * ny];
        for v in &votes {
            let (i, j) = cell_of(v);
            acc[j * nx + i].0 += 1.0;
            acc[j * nx + i].1 += v;
        }
        // The same over each 3 x 3 neighbourhood.
        let mut sum = vec![(0.0f64, V2::zeros()); nx * ny];
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let s = &mut sum[j * nx + i];
                for jj in j - 1..=j + 1 {
                    for ii in i - 1..=i + 1 {
                        s.0 += acc[jj * nx + ii].0;
                        s.1 += acc[jj * nx + ii].1;
                    }
                }
            }
        }
        let min_votes = self.cfg.min_votes * self.rim_length;
        let mut peaks: Vec<(f64, V2)> = Vec::new();
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let (n, m) = sum[j * nx + i];
                if n < min_votes {
                    continue;
                }
                // A local maximum (ties go to the first in scan order).
                let before = [(i - 1, j - 1), (i, j - 1), (i + 1, j - 1), (i - 1, j)];
                let after = [(i + 1, j), (i - 1, j + 1), (i, j + 1), (i + 1, j + 1)];
                if before.iter().all(|&(ii, jj)| n > sum[jj * nx + ii].0)
                    && after.iter().all(|&(ii, jj)| n >= sum[jj * nx + ii].0)
                {
                    // At the mean of the votes around it.
                    peaks.push((n, m / n));
                }
            }
        }
        peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
        // Strongest first, none within the least separation of a stronger one.
        let mut seeds: Vec<V2> = Vec::new();
        for (_, c) in peaks {
            if seeds.iter().all(|s| (s - c).norm() >= self.min_separation()) {
                seeds.push(c);
            }
        }
        seeds
    }

    /// The cup whose outline is nearest to `p`, and the signed distance.
    fn nearest(&self, cups: &[V2], p: V2) -> Option<(usize, f64)> {
        cups.iter()
            .enumerate()
            .map(|(k, c)| (k, self.outline.distance(*c, p)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Gauss–Newton on the union of the outlines: each boundary point's
    /// residual is its signed distance to the union (to the nearest outline),
    /// which moves only that cup; robust weights.
    fn refine(&self, cups: &mut [V2]) {
        let (huber, outlier) = (self.cfg.huber_px * self.px, self.cfg.outlier_px * self.px);
        let eps = 1e-6;
        for _ in 0..self.cfg.iterations {
            let mut normal = vec![(Matrix2::<f64>::zeros(), V2::zeros()); cups.len()];
            for e in self.edges {
                let Some((k, r)) = self.nearest(cups, e.p) else {
                    return;
                };
                if r.abs() > outlier {
                    continue;
                }
                let weight = if r.abs() <= huber { 1.0 } else { huber / r.abs() };
                let c = cups[k];
                let d = |dc: V2| self.outline.distance(c + dc, e.p);
                let g = V2::new(
                    (d(V2::new(eps, 0.0)) - d(V2::new(-eps, 0.0))) / (2.0 * eps),
                    (d(V2::new(0.0, eps)) - d(V2::new(0.0, -eps))) / (2.0 * eps),
                );
                normal[k].0 += weight * g * g.transpose();
                normal[k].1 -= weight * g * r;
            }
            let mut largest = 0.0f64;
            for (c, (a, b)) in cups.iter_mut().zip(normal) {
                // A little damping keeps a cup with one-sided support in place.
                let a = a + Matrix2::identity() * 1e-3;
                if let Some(step) = a.lu().solve(&b) {
                    let step = step.cap_magnitude(2.0 * self.outline.rim);
                    *c += step;
                    largest = largest.max(step.norm());
                }
            }
            if largest < 1e-7 {
                break;
            }
        }
    }

    fn support(&self, cups: &[V2]) -> Vec<Support> {
        let (huber, outlier) = (self.cfg.huber_px * self.px, self.cfg.outlier_px * self.px);
        let mut support = vec![Support::default(); cups.len()];
        for e in self.edges {
            if let Some((k, r)) = self.nearest(cups, e.p)
                && r.abs() <= huber
            {
                support[k].on += 1;
            }
            for (k, c) in cups.iter().enumerate() {
                if self.outline.distance(*c, e.p) < -outlier {
                    support[k].inside += 1;
                }
            }
        }
        support
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_distance_of_two_discs() {
        let (a, b) = (V2::new(0.0, 0.0), V2::new(0.0, 1.0));
        // Beyond either end: distance to that disc.
        assert!((hull_distance(V2::new(0.0, -2.0), a, 0.5, b, 0.3) - 1.5).abs() < 1e-12);
        assert!((hull_distance(V2::new(0.0, 3.0), a, 0.5, b, 0.3) - 1.7).abs() < 1e-12);
        // Equal discs: a capsule, the side at distance x - r.
        assert!((hull_distance(V2::new(2.0, 0.5), a, 0.5, b, 0.5) - 1.5).abs() < 1e-12);
        assert!((hull_distance(V2::new(0.0, 0.5), a, 0.5, b, 0.5) + 0.5).abs() < 1e-12);
        // One disc inside the other.
        assert!((hull_distance(V2::new(3.0, 0.0), a, 2.0, b, 0.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn each_outline_point_votes_for_its_centre() {
        let o = Outline {
            camera: V2::new(0.8, 0.0),
            scale: 0.945,
            rim: 0.04,
            foot_radius: 0.0378,
        };
        let c = V2::new(1.55, -0.1);
        let (mut rim, mut foot) = (0, 0);
        for k in 0..360 {
            let u = V2::new((k as f64).to_radians().cos(), (k as f64).to_radians().sin());
            // The outline's point with outward normal u: the support point.
            let p = if o.rim_lead(c, u) > 0.0 {
                rim += 1;
                c + u * o.rim
            } else {
                foot += 1;
                o.foot(c) + u * o.foot_radius
            };
            assert!(o.distance(c, p).abs() < 1e-12);
            if let Some(v) = o.centre_through(p, u, 0.25) {
                assert!((v - c).norm() < 1e-12, "{k}: {v:?}");
            }
        }
        assert!(rim > 150 && foot > 150, "{rim} {foot}");
    }

    /// Paints cups as the outline model says a camera sees them (red on the
    /// table's green, 16 samples a pixel), through a slightly tilted
    /// camera, and finds them again.
    #[test]
    fn finds_painted_cups_through_a_tilted_camera() {
        let camera = PinholeCamera {
            width: 640,
            height: 480,
            focal: 659.0,
            position: Vector3::new(0.8, 0.02, 2.0),
            rotation: nalgebra::Rotation3::from_euler_angles(0.04, -0.03, 0.02).into_inner(),
        };
        let spec = crate::layout::Table::Seed.cup();
        let outline = Outline::new(&camera, &spec, 0.0).unwrap();
        let truth: Vec<V2> = [
            // A rack, a lone cup, one right under the camera.
            (1.5, 0.0),
            (1.578, -0.045),
            (1.578, 0.045),
            (1.656, -0.09),
            (1.656, 0.0),
            (1.656, 0.09),
            (1.1, 0.3),
            (0.79, -0.01),
        ]
        .iter()
        .map(|&(x, y)| V2::new(x, y))
        .collect();
        let img = RgbImage::from_fn(640, 480, |u, v| {
            let mut red = 0.0;
            for k in 0..16 {
                let uv = [
                    u as f64 + (k % 4) as f64 / 4.0 + 0.125,
                    v as f64 + (k / 4) as f64 / 4.0 + 0.125,
                ];
                let p = camera.back_project(uv, spec.height).unwrap().xy();
                if truth.iter().any(|c| outline.distance(*c, p) < 0.0) {
                    red += 1.0 / 16.0;
                }
            }
            let mix = |a: f64, b: f64| (a * red + b * (1.0 - red)).round() as u8;
            // The rendered walls' red and the table's green.
            image::Rgb([mix(115.0, 29.0), mix(12.0, 80.0), mix(12.0, 51.0)])
        });
        let found = detect_cups(&img, &camera, &spec, 0.0, &CupConfig::default());
        assert_eq!(found.len(), truth.len(), "{found:?}");
        for c in &truth {
            let err = found
                .iter()
                .map(|f| (f.rim_centre.xy() - c).norm())
                .fold(f64::INFINITY, f64::min);
            // Measured: 0.02 ... 0.11 mm.
            assert!(err < 0.25e-3, "cup at {c:?} off by {:.2} mm", err * 1e3);
        }
        for f in &found {
            assert!((f.rim_centre.z - spec.height).abs() < 1e-12);
            let back = camera.back_project(f.pixel, spec.height).unwrap();
            assert!((back - f.rim_centre).norm() < 1e-9);
            assert!((f.radius_px - 659.0 * 0.04 / 1.89).abs() < 0.5, "{}", f.radius_px);
        }
    }
}
