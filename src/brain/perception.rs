//! Looking at the table: the ball and cup detectors on an overhead image,
//! with the camera as the brain knows it (its calibration) and the table's
//! height from its own model.

use crate::brain::vision::{
    CupConfig, CupSpec, DetectedCup, Detections, DetectorConfig, PinholeCamera, detect_balls, detect_cups,
};
use crate::plant::BallKind;
use image::RgbImage;
use nalgebra::Vector3;

/// An overhead image and the camera as the brain knows it.
pub struct CameraFrame {
    pub image: RgbImage,
    pub camera: PinholeCamera,
    /// Time the image took to arrive (ms).
    pub render_ms: f64,
}

/// An overhead image taken before the brain knew its camera (the look it
/// takes before the calibration): a [`CameraFrame`] once it does.
pub struct Snapshot {
    pub image: RgbImage,
    /// Time the image took to arrive (ms).
    pub render_ms: f64,
}

impl Snapshot {
    /// The image seen through `camera` (the calibration's, at the image's size).
    pub fn through(self, camera: &PinholeCamera) -> CameraFrame {
        CameraFrame {
            image: self.image,
            camera: camera.clone(),
            render_ms: self.render_ms,
        }
    }
}

/// Brain: locates balls of the known radius on the known table top.
pub fn locate(frame: &CameraFrame, ball: BallKind, table_z: f64, cfg: &DetectorConfig) -> Detections {
    detect_balls(&frame.image, &frame.camera, ball.radius(), table_z, cfg)
}

/// Brain: locates cups of the nominal `spec` standing on the known table top.
pub fn locate_cups(frame: &CameraFrame, spec: &CupSpec, table_z: f64, cfg: &CupConfig) -> Vec<DetectedCup> {
    detect_cups(&frame.image, &frame.camera, spec, table_z, cfg)
}

/// Where the brain believes the rack is: cups it was told about and rims it
/// sees are paired closest pair first (so a moved cup does not take its
/// neighbour's rim), up to `max_shift` (m) apart; a cup it does not see
/// stays where it was told to be.
pub fn believed_rack(told: &[Vector3<f64>], seen: &[DetectedCup], max_shift: f64) -> Vec<Vector3<f64>> {
    rack_present(told, seen, max_shift).0
}

/// The told rack as seen ([`believed_rack`]), and for each cup whether a
/// rim was paired with it (in a game, a cup not seen has been taken away).
pub fn rack_present(
    told: &[Vector3<f64>],
    seen: &[DetectedCup],
    max_shift: f64,
) -> (Vec<Vector3<f64>>, Vec<bool>) {
    let pairs = pair_rims(told, seen, |_| max_shift);
    let rack = told
        .iter()
        .zip(&pairs)
        .map(|(t, p)| p.map_or(*t, |i| seen[i].rim_centre))
        .collect();
    (rack, pairs.iter().map(Option::is_some).collect())
}

/// For each cup of `told`, the rim of `seen` paired with it: closest pairs
/// first (so a moved cup does not take its neighbour's rim), cup `k` only
/// with a rim within `max_shift(k)` (m) of it.
pub fn pair_rims(
    told: &[Vector3<f64>],
    seen: &[DetectedCup],
    max_shift: impl Fn(usize) -> f64,
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, usize, usize)> = (0..told.len())
        .flat_map(|k| {
            seen.iter()
                .enumerate()
                .map(move |(i, c)| ((c.rim_centre - told[k]).xy().norm(), k, i))
        })
        .filter(|&(d, k, _)| d <= max_shift(k))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut paired, mut rim_used) = (vec![None; told.len()], vec![false; seen.len()]);
    for (_, k, i) in pairs {
        if paired[k].is_none() && !rim_used[i] {
            (paired[k], rim_used[i]) = (Some(i), true);
        }
    }
    paired
}

/// A rack it was not told about, as it sees it: the rims found, numbered
/// nearest the robot first (by x, then y), as the rules number a random
/// rack's cups.
pub fn rack_as_seen(seen: &[DetectedCup]) -> Vec<Vector3<f64>> {
    let mut rims: Vec<Vector3<f64>> = seen.iter().map(|c| c.rim_centre).collect();
    rims.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    rims
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::brain::vision::DetectedCup;

    /// A rim seen at (x, y), 11 cm up (also for `brain::rack`'s tests).
    pub(crate) fn rim(x: f64, y: f64) -> DetectedCup {
        DetectedCup {
            rim_centre: Vector3::new(x, y, 0.11),
            pixel: [0.0; 2],
            radius_px: 10.0,
        }
    }

    #[test]
    fn the_believed_rack_takes_seen_rims_closest_first_and_keeps_unseen_cups() {
        let told = [
            Vector3::new(1.5, 0.0, 0.11),
            Vector3::new(1.57, -0.04, 0.11),
            Vector3::new(1.57, 0.04, 0.11),
        ];
        // Cup 0 moved 10 cm (farther than its neighbour's rim is from where
        // cup 0 was told to be: 8 cm); cup 2 not seen; one far-off blob.
        let seen = [rim(1.5701, -0.0399), rim(1.4, 0.0), rim(3.0, 0.0)];
        let rack = believed_rack(&told, &seen, 0.15);
        assert_eq!(rack[0], Vector3::new(1.4, 0.0, 0.11));
        assert_eq!(rack[1], Vector3::new(1.5701, -0.0399, 0.11));
        assert_eq!(rack[2], told[2]);
    }
}
