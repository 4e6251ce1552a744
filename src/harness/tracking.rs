//! A tracking broadcast camera: it stands where a model camera stands and
//! pans and tilts (MuJoCo's free camera, no roll) just enough to keep a
//! point it is told to follow (the ball, ground truth: this is the
//! harness's video, never the robot's view) inside a safe box of the frame;
//! with nothing to follow, or while the point is well inside, it eases back
//! to the model camera's own framing. A camera that moves only when it
//! must keeps the usual shot still, and never loses a lob or a wild bounce.

use crate::brain::vision::camera::PinholeCamera;
use crate::error::{Error, Result};
use crate::mujoco::{CameraId, Simulation, View};
use nalgebra::{Matrix3, Vector3};

/// The safe box: this fraction of the half-frame in from each edge.
const MARGIN: f64 = 0.12;
/// Time constant (s) of the ease back to the home framing.
const EASE_S: f64 = 0.8;
/// Steepest tilt (rad): the free camera's frame degenerates at ±90°.
const MAX_PITCH: f64 = 1.4;

/// The camera's state: where it stands and where it points.
#[derive(Debug, Clone)]
pub struct Tracker {
    position: Vector3<f64>,
    /// Pan (about +z from +x) and tilt (above the horizontal), rad.
    home: (f64, f64),
    aim: (f64, f64),
    fovy_deg: f64,
    /// Width over height of the frames.
    aspect: f64,
    /// Fraction of the frame's height at its bottom the point is kept
    /// above (where a caption covers the frame).
    bottom_reserve: f64,
}

/// View direction, image up and image right of a pan and tilt (MuJoCo's
/// free-camera frame).
fn frame((yaw, pitch): (f64, f64)) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    (
        Vector3::new(cp * cy, cp * sy, sp),
        Vector3::new(-sp * cy, -sp * sy, cp),
        Vector3::new(sy, -cy, 0.0),
    )
}

impl Tracker {
    /// A tracker at model camera `camera`, pointing as it does, for frames
    /// of `width` × `height`. The free camera has the model's global field
    /// of view and no roll, so `camera` must have the same and none.
    pub fn new(sim: &Simulation, camera: CameraId, width: u32, height: u32) -> Result<Tracker> {
        let m = sim.model();
        let (position, r) = sim.camera_frame(camera);
        let fovy_deg = m.free_camera_fovy();
        let rolled = r.column(0).z.abs() > 1e-6;
        if rolled || (m.camera_fovy(camera) - fovy_deg).abs() > 1e-6 {
            return Err(Error::InvalidArgument {
                name: "tracking camera",
                value: format!("fovy {} deg, x axis {:?}", m.camera_fovy(camera), r.column(0)),
                expected: "no roll and the fovy of <visual><global>",
            });
        }
        let forward = -r.column(2);
        let home = (forward.y.atan2(forward.x), forward.z.asin());
        Ok(Tracker {
            position,
            home,
            aim: home,
            fovy_deg,
            aspect: width as f64 / height as f64,
            bottom_reserve: 0.0,
        })
    }

    /// Keeps the point above the bottom `fraction` of the frame.
    pub fn reserve_bottom(&mut self, fraction: f64) {
        self.bottom_reserve = fraction.clamp(0.0, 0.5);
    }

    /// The next frame's aim, `dt` s after the last: eased towards home,
    /// then turned as little as keeps `target` in the safe box.
    pub fn step(&mut self, target: Option<&Vector3<f64>>, dt: f64) {
        let k = 1.0 - (-dt / EASE_S).exp();
        let dyaw = (self.home.0 - self.aim.0)
            .sin()
            .atan2((self.home.0 - self.aim.0).cos());
        self.aim = (self.aim.0 + k * dyaw, self.aim.1 + k * (self.home.1 - self.aim.1));
        if let Some(t) = target {
            self.keep_in_frame(t);
        }
    }

    /// Turns by the angles that bring `t` to the safe box's edge (a few
    /// rounds: a pan also shifts a point vertically when tilted).
    fn keep_in_frame(&mut self, t: &Vector3<f64>) {
        let half_y = (0.5 * self.fovy_deg).to_radians().tan();
        let (ax, ay) = (half_y * self.aspect * (1.0 - MARGIN), half_y * (1.0 - MARGIN));
        let low = -ay + 2.0 * half_y * self.bottom_reserve;
        let d = t - self.position;
        for _ in 0..6 {
            let (forward, up, right) = frame(self.aim);
            let depth = d.dot(&forward);
            if depth <= 1e-6 {
                // Behind the camera: face it.
                self.aim = (d.y.atan2(d.x), d.z.atan2(d.xy().norm()));
                continue;
            }
            let (x, y) = (d.dot(&right) / depth, d.dot(&up) / depth);
            self.aim.0 -= x.atan() - x.clamp(-ax, ax).atan();
            self.aim.1 += y.atan() - y.clamp(low, ay).atan();
            self.aim.1 = self.aim.1.clamp(-MAX_PITCH, MAX_PITCH);
        }
    }

    /// The free camera for the current aim.
    pub fn view(&self) -> View {
        let (forward, _, _) = frame(self.aim);
        View::Free {
            lookat: (self.position + forward).into(),
            distance: 1.0,
            azimuth: self.aim.0.to_degrees(),
            elevation: self.aim.1.to_degrees(),
        }
    }

    /// The current aim as a pinhole camera for `width` × `height` frames.
    pub fn camera(&self, width: u32, height: u32) -> PinholeCamera {
        let (forward, up, right) = frame(self.aim);
        let rotation = Matrix3::from_columns(&[right, up, -forward]);
        PinholeCamera::from_pose(width, height, self.fovy_deg, self.position, rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tracker() -> Tracker {
        let home = (std::f64::consts::FRAC_PI_2, -0.3);
        Tracker {
            position: Vector3::new(0.8, -2.6, 1.3),
            home,
            aim: home,
            fovy_deg: 45.0,
            aspect: 4.0 / 3.0,
            bottom_reserve: 0.2,
        }
    }

    fn pixel(t: &Tracker, p: &Vector3<f64>) -> [f64; 2] {
        t.camera(640, 480).project(p).unwrap()
    }

    #[test]
    fn a_point_leaving_the_frame_is_kept_at_the_safe_box_edge() {
        let mut t = tracker();
        for p in [
            Vector3::new(4.0, 0.0, 0.5),
            Vector3::new(-2.0, 0.5, 1.0),
            Vector3::new(0.8, 0.0, 3.0),
            Vector3::new(1.0, -1.0, -0.7),
        ] {
            t.step(Some(&p), 1.0 / 30.0);
            let [u, v] = pixel(&t, &p);
            let (mx, my) = (0.5 * MARGIN * 640.0, 0.5 * MARGIN * 480.0);
            assert!(u >= mx - 0.5 && u <= 640.0 - mx + 0.5, "{p:?}: u {u}");
            assert!(v >= my - 0.5 && v <= 480.0 * 0.8 - my + 0.5, "{p:?}: v {v}");
        }
    }

    #[test]
    fn with_nothing_to_follow_it_eases_home_and_a_point_in_the_box_moves_nothing() {
        let mut t = tracker();
        t.step(Some(&Vector3::new(4.0, 0.0, 0.5)), 1.0 / 30.0);
        assert!(t.aim.0 < t.home.0 - 0.1);
        for _ in 0..150 {
            t.step(None, 1.0 / 30.0);
        }
        assert!((t.aim.0 - t.home.0).abs() < 1e-3 && (t.aim.1 - t.home.1).abs() < 1e-3);
        let centre = t.position + frame(t.aim).0 * 3.0;
        t.step(Some(&centre), 1.0 / 30.0);
        assert!((t.aim.0 - t.home.0).abs() < 1e-3);
    }
}
