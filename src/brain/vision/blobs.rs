//! Connected components of a binary mask (8-connectivity, one pass with
//! union–find over labels), with the moments each blob needs: area,
//! centroid, second moments, bounding box.

use image::GrayImage;

/// One connected component.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Blob {
    /// Pixel count.
    pub area: u32,
    /// Centroid in continuous image coordinates (pixel `(u, v)` covers
    /// `[u, u+1) x [v, v+1)`, so its centre is `(u + 0.5, v + 0.5)`).
    pub centroid: [f64; 2],
    /// Central second moments (mu20, mu11, mu02) divided by the area.
    pub moments: [f64; 3],
    /// Bounding box `[u_min, v_min, u_max, v_max]`, inclusive.
    pub bbox: [u32; 4],
}

impl Blob {
    /// Ratio of the minor to the major axis of the blob's inertia ellipse
    /// (1 for a disc).
    pub fn inertia_ratio(&self) -> f64 {
        let [a, b, c] = self.moments;
        let tr = a + c;
        let det = (a - c).powi(2) + 4.0 * b * b;
        let l1 = 0.5 * (tr + det.sqrt());
        let l2 = 0.5 * (tr - det.sqrt());
        if l1 <= 0.0 { 0.0 } else { (l2.max(0.0) / l1).sqrt() }
    }

    /// Area over the area of the ellipse with the same second moments
    /// (1 for a filled ellipse, less for ragged or holed shapes).
    pub fn fill_ratio(&self) -> f64 {
        let [a, b, c] = self.moments;
        let det = (a * c - b * b).max(0.0);
        // A filled ellipse with semi-axes p, q has moments p^2/4, q^2/4.
        let ellipse_area = 4.0 * std::f64::consts::PI * det.sqrt();
        if ellipse_area <= 0.0 {
            0.0
        } else {
            self.area as f64 / ellipse_area
        }
    }

    /// The blob as seen in an image of which its own is the window at
    /// column `x`, row `y`.
    pub fn shifted(&self, x: u32, y: u32) -> Blob {
        let [u0, v0, u1, v1] = self.bbox;
        Blob {
            centroid: [self.centroid[0] + f64::from(x), self.centroid[1] + f64::from(y)],
            bbox: [u0 + x, v0 + y, u1 + x, v1 + y],
            ..*self
        }
    }

    /// Whether the blob touches the image border (it may be cut off).
    pub fn touches_border(&self, width: u32, height: u32) -> bool {
        self.bbox[0] == 0 || self.bbox[1] == 0 || self.bbox[2] + 1 >= width || self.bbox[3] + 1 >= height
    }
}

#[derive(Clone, Copy, Default)]
struct Acc {
    n: u64,
    sx: f64,
    sy: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
    bbox: [u32; 4],
}

impl Acc {
    fn add(&mut self, x: u32, y: u32) {
        if self.n == 0 {
            self.bbox = [x, y, x, y];
        } else {
            self.bbox[0] = self.bbox[0].min(x);
            self.bbox[1] = self.bbox[1].min(y);
            self.bbox[2] = self.bbox[2].max(x);
            self.bbox[3] = self.bbox[3].max(y);
        }
        let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
        self.n += 1;
        self.sx += fx;
        self.sy += fy;
        self.sxx += fx * fx;
        self.sxy += fx * fy;
        self.syy += fy * fy;
    }
    fn blob(&self) -> Blob {
        let n = self.n as f64;
        let (cx, cy) = (self.sx / n, self.sy / n);
        Blob {
            area: self.n as u32,
            centroid: [cx, cy],
            moments: [
                self.sxx / n - cx * cx,
                self.sxy / n - cx * cy,
                self.syy / n - cy * cy,
            ],
            bbox: self.bbox,
        }
    }

    fn merge(&mut self, o: &Acc) {
        if o.n == 0 {
            return;
        }
        if self.n == 0 {
            *self = *o;
            return;
        }
        self.n += o.n;
        self.sx += o.sx;
        self.sy += o.sy;
        self.sxx += o.sxx;
        self.sxy += o.sxy;
        self.syy += o.syy;
        self.bbox = [
            self.bbox[0].min(o.bbox[0]),
            self.bbox[1].min(o.bbox[1]),
            self.bbox[2].max(o.bbox[2]),
            self.bbox[3].max(o.bbox[3]),
        ];
    }
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[i as usize];
        parent[i as usize] = parent[p as usize];
        i = p;
    }
    i
}

/// The 8-connected components of the non-zero pixels of `mask`.
pub fn connected_components(mask: &GrayImage) -> Vec<Blob> {
    let (w, h) = (mask.width() as usize, mask.height() as usize);
    let px = mask.as_raw();
    // Labels of the previous and current row; 0 = background.
    let mut prev = vec![0u32; w];
    let mut cur = vec![0u32; w];
    let mut parent: Vec<u32> = vec![0];
    let mut acc: Vec<Acc> = vec![Acc::default()];
    for y in 0..h {
        let row = &px[y * w..(y + 1) * w];
        for x in 0..w {
            if row[x] == 0 {
                cur[x] = 0;
                continue;
            }
            // Already-labelled neighbours: W, NW, N, NE.
            let mut label = 0u32;
            let neighbours = [
                if x > 0 { cur[x - 1] } else { 0 },
                if x > 0 { prev[x - 1] } else { 0 },
                prev[x],
                if x + 1 < w { prev[x + 1] } else { 0 },
            ];
            for n in neighbours {
                if n == 0 {
                    continue;
                }
                if label == 0 {
                    label = find(&mut parent, n);
                } else {
                    let (a, b) = (find(&mut parent, label), find(&mut parent, n));
                    if a != b {
                        let (lo, hi) = (a.min(b), a.max(b));
                        parent[hi as usize] = lo;
                        label = lo;
                    }
                }
            }
            if label == 0 {
                label = parent.len() as u32;
                parent.push(label);
                acc.push(Acc::default());
            }
            cur[x] = label;
            acc[label as usize].add(x as u32, y as u32);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    // Fold every label's statistics into its root.
    let mut roots: Vec<Acc> = vec![Acc::default(); parent.len()];
    for l in 1..parent.len() as u32 {
        let r = find(&mut parent, l);
        roots[r as usize].merge(&acc[l as usize]);
    }
    roots.iter().filter(|a| a.n > 0).map(Acc::blob).collect()
}

/// The 8-connected components of the pixels for which `inside(x, y)` holds
/// that contain at least one pixel of the grid with spacing `stride`.
///
/// Only the grid is tested up front; components are then grown by flood fill
/// at full resolution, testing each pixel at most once. A blob at least
/// `stride` pixels across in both directions always contains a grid pixel,
/// so for such blobs the result equals [`connected_components`] on the full
/// mask, at a fraction of the cost when blobs are small and few.
pub fn sparse_components(
    width: u32,
    height: u32,
    stride: u32,
    inside: impl FnMut(u32, u32) -> bool,
) -> Vec<Blob> {
    sparse_components_visit(width, height, stride, inside, |_, _, _| {})
}

/// [`sparse_components`], calling `visit(k, x, y)` for every pixel `(x, y)`
/// of the `k`-th blob of the result as the blob is grown (for callers that
/// need the pixels themselves, such as their outlines).
pub fn sparse_components_visit(
    width: u32,
    height: u32,
    stride: u32,
    mut inside: impl FnMut(u32, u32) -> bool,
    mut visit: impl FnMut(usize, u32, u32),
) -> Vec<Blob> {
    const UNKNOWN: u8 = 0;
    const IN: u8 = 1;
    const OUT: u8 = 2;
    const DONE: u8 = 3;
    let (w, h) = (width as usize, height as usize);
    let stride = stride.max(1) as usize;
    let mut state = vec![UNKNOWN; w * h];
    let mut stack: Vec<(u32, u32)> = Vec::new();
    let mut blobs = Vec::new();
    for gy in (stride / 2..h).step_by(stride) {
        for gx in (stride / 2..w).step_by(stride) {
            let i = gy * w + gx;
            // Grid pixels are tested without touching `state` unless a blob
            // starts here (or was already grown through here).
            if state[i] != UNKNOWN || !inside(gx as u32, gy as u32) {
                continue;
            }
            let mut acc = Acc::default();
            state[i] = DONE;
            stack.push((gx as u32, gy as u32));
            while let Some((x, y)) = stack.pop() {
                acc.add(x, y);
                visit(blobs.len(), x, y);
                let (x0, x1) = (x.saturating_sub(1), (x + 1).min(width - 1));
                let (y0, y1) = (y.saturating_sub(1), (y + 1).min(height - 1));
                for ny in y0..=y1 {
                    for nx in x0..=x1 {
                        let j = ny as usize * w + nx as usize;
                        if state[j] == UNKNOWN {
                            state[j] = if inside(nx, ny) { IN } else { OUT };
                        }
                        if state[j] == IN {
                            state[j] = DONE;
                            stack.push((nx, ny));
                        }
                    }
                }
            }
            blobs.push(acc.blob());
        }
    }
    blobs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_and_measures_components() {
        let mut m = GrayImage::new(20, 10);
        // A 3x3 square at (2..5, 2..5) and a diagonal pair at (10,1),(11,2)
        // (8-connected), plus a U shape that merges two label runs.
        for y in 2..5 {
            for x in 2..5 {
                m.put_pixel(x, y, image::Luma([255]));
            }
        }
        m.put_pixel(10, 1, image::Luma([255]));
        m.put_pixel(11, 2, image::Luma([255]));
        for (x, y) in [(15, 5), (17, 5), (15, 6), (17, 6), (15, 7), (16, 7), (17, 7)] {
            m.put_pixel(x, y, image::Luma([255]));
        }
        let mut blobs = connected_components(&m);
        blobs.sort_by(|a, b| a.centroid[0].total_cmp(&b.centroid[0]));
        assert_eq!(blobs.len(), 3);
        assert_eq!(blobs[0].area, 9);
        assert_eq!(blobs[0].centroid, [3.5, 3.5]);
        assert_eq!(blobs[0].bbox, [2, 2, 4, 4]);
        assert_eq!(blobs[1].area, 2);
        assert_eq!(blobs[2].area, 7);
        // The sparse search finds the same blobs that its grid touches.
        let mut sparse = sparse_components(20, 10, 1, |x, y| m.get_pixel(x, y)[0] != 0);
        sparse.sort_by(|a, b| a.centroid[0].total_cmp(&b.centroid[0]));
        assert_eq!(sparse.len(), 3);
        for (a, b) in sparse.iter().zip(&blobs) {
            assert_eq!(a.area, b.area);
            assert!(
                (a.centroid[0] - b.centroid[0]).abs() < 1e-12
                    && (a.centroid[1] - b.centroid[1]).abs() < 1e-12
            );
            assert_eq!(a.bbox, b.bbox);
        }
        // The visitor sees every pixel of every blob once.
        let mut seen = Vec::new();
        let visited = sparse_components_visit(
            20,
            10,
            1,
            |x, y| m.get_pixel(x, y)[0] != 0,
            |k, x, y| seen.push((k, x, y)),
        );
        seen.sort();
        seen.dedup();
        for (k, blob) in visited.iter().enumerate() {
            assert_eq!(seen.iter().filter(|s| s.0 == k).count(), blob.area as usize);
            assert!(
                seen.iter()
                    .filter(|s| s.0 == k)
                    .all(|s| m.get_pixel(s.1, s.2)[0] != 0)
            );
        }
    }
}
