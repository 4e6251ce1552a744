//! Where a thrown ball came down (ground truth, for scoring): its free
//! flight followed step by step to where it passes down through the rims'
//! height. A ball that touches a rim on its way down is followed on from
//! its last free step as it would have flown: where the deflected ball
//! came down is not where it was thrown.

use nalgebra::Vector3;

/// Height above the rims within which a touch is one of a rim (or a cup's
/// top): more than any ball's radius.
pub const RIM_BAND: f64 = 0.06;
/// An acceleration this far (m/s²) from gravity's is a touch: the air's
/// forces on a ping-pong ball at 8 m/s are under 10 m/s², a rim's
/// hundreds.
pub const TOUCH_ACCEL: f64 = 30.0;

/// A ball's flight, followed step by step down to a height.
#[derive(Debug, Clone, Default)]
pub struct Descent {
    /// The world's gravity (m/s²).
    gravity: Vector3<f64>,
    /// The last step's velocity (m/s) and the last free step's
    /// acceleration (m/s²): gravity and the air's forces.
    last_velocity: Option<Vector3<f64>>,
    free_accel: Option<Vector3<f64>>,
    crossing: Option<[f64; 2]>,
}

impl Descent {
    /// A flight under `gravity` (m/s²), not yet followed.
    pub fn new(gravity: Vector3<f64>) -> Descent {
        Descent {
            gravity,
            ..Descent::default()
        }
    }

    /// Where the free flight came down through the height (x, y), once it has.
    pub fn crossing(&self) -> Option<[f64; 2]> {
        self.crossing
    }

    /// One step of the ball from `before` to `p`, `dt` seconds: where its
    /// free flight comes down through height `z`.
    pub fn note(&mut self, before: &Vector3<f64>, p: &Vector3<f64>, z: f64, dt: f64) {
        let v = (p - before) / dt;
        let last = self.last_velocity.replace(v);
        if self.crossing.is_some() {
            return;
        }
        if before.z >= z && p.z < z {
            let c = before + (p - before) * ((before.z - z) / (before.z - p.z));
            self.crossing = Some([c.x, c.y]);
            return;
        }
        let Some(last) = last else { return };
        let a = (v - last) / dt;
        if (a - self.gravity).norm() <= TOUCH_ACCEL {
            self.free_accel = Some(a);
            return;
        }
        if let Some(free) = self.free_accel
            && last.z < 0.0
            && (z..z + RIM_BAND).contains(&before.z)
        {
            self.crossing = free_crossing(before, &(last + free * (dt / 2.0)), &free, z);
        }
    }
}

/// Where a ball at `p` moving at `v` under a constant acceleration `a`
/// (m, m/s, m/s²) comes down through height `z`.
fn free_crossing(p: &Vector3<f64>, v: &Vector3<f64>, a: &Vector3<f64>, z: f64) -> Option<[f64; 2]> {
    // p.z + v.z τ + a.z τ²/2 = z, the later root (descending).
    let (qa, qb, qc) = (a.z / 2.0, v.z, p.z - z);
    let tau = if qa.abs() < 1e-12 {
        -qc / qb
    } else {
        (-qb - (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa)
    };
    (tau.is_finite() && tau >= 0.0).then(|| {
        let c = p + v * tau + a * (tau * tau / 2.0);
        [c.x, c.y]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);
    const DT: f64 = 1e-3;

    /// A free flight from `p` at `v`, one point a millisecond for `n` ms.
    fn flight(p: Vector3<f64>, v: Vector3<f64>, n: usize) -> Vec<Vector3<f64>> {
        (0..=n)
            .map(|k| {
                let t = k as f64 * DT;
                p + v * t + G * (t * t / 2.0)
            })
            .collect()
    }

    fn follow(o: &mut Descent, points: &[Vector3<f64>]) {
        for w in points.windows(2) {
            o.note(&w[0], &w[1], 0.11, DT);
        }
    }

    #[test]
    fn the_landing_is_where_the_ball_comes_down_through_the_rims() {
        let v = Vector3::new;
        // Down through the rims' height between two steps: interpolated.
        let mut o = Descent::new(G);
        follow(
            &mut o,
            &[v(1.40, 0.0, 0.30), v(1.45, 0.0, 0.15), v(1.50, 0.0, 0.07)],
        );
        assert_eq!(o.crossing(), Some([1.475, 0.0]));
        // Rising after the release is no landing.
        let mut o = Descent::new(G);
        follow(
            &mut o,
            &[v(0.3, 0.0, 0.12), v(0.35, 0.0, 0.15), v(0.4, 0.0, 0.16)],
        );
        assert_eq!(o.crossing(), None);
    }

    #[test]
    fn a_ball_that_touches_a_rim_above_the_rims_height_lands_where_its_free_flight_would_have() {
        // Coming down at 45°, it touches a rim's top with its centre 2.5 cm
        // above the rims' height, and is deflected up and on.
        let (p0, v0) = (Vector3::new(1.0, 0.02, 0.6), Vector3::new(3.0, 0.1, 0.0));
        let free = flight(p0, v0, 400);
        let touch = free.iter().position(|p| p.z < 0.135).unwrap();
        let mut path = free[..touch].to_vec();
        let last = path[touch - 1];
        path.extend([
            last + Vector3::new(0.003, 0.0, 0.002),
            last + Vector3::new(0.006, 0.0, 0.004),
        ]);
        let mut o = Descent::new(G);
        follow(&mut o, &path);
        // The undeflected flight's own crossing, from the parabola.
        let t = ((p0.z - 0.11) * 2.0 / 9.81).sqrt();
        let [x, y] = o.crossing().expect("a landing");
        assert!((x - (p0.x + v0.x * t)).abs() < 1e-6, "x {x}");
        assert!((y - (p0.y + v0.y * t)).abs() < 1e-6, "y {y}");
        // Where the deflected ball later comes down is not it.
        let mut o = Descent::new(G);
        follow(&mut o, &path[..touch]);
        assert_eq!(o.crossing(), None);
    }

    #[test]
    fn the_fingers_push_at_the_release_is_no_touch() {
        // Pushed for 10 ms while rising, then free down through the rims.
        let mut path = vec![Vector3::new(0.0, 0.0, 0.5)];
        let mut v = Vector3::new(3.0, 0.0, 1.0);
        for k in 0..10 {
            v += Vector3::new(0.1, 0.0, -0.1) * (10 - k) as f64 / 10.0;
            path.push(path.last().unwrap() + v * DT);
        }
        let from = *path.last().unwrap();
        path.extend(flight(from, v, 600).into_iter().skip(1));
        let mut o = Descent::new(G);
        follow(&mut o, &path);
        let c = path.windows(2).find(|w| w[0].z >= 0.11 && w[1].z < 0.11).unwrap();
        let [x, _] = o.crossing().expect("a landing");
        assert!(
            x >= c[0].x && x <= c[1].x,
            "{x} not between {} and {}",
            c[0].x,
            c[1].x
        );
    }
}
