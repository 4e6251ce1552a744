use beerpong::ballistics::*;
use beerpong::kinematics::*;
use beerpong::scene::*;
use nalgebra::{Vector3, Vector6};
fn main() {
    let pi = std::f64::consts::PI;
    let lim = [pi, pi, pi, 2.0 * pi, 2.0 * pi, 2.0 * pi];
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let fm = Scene::load(kind).unwrap().flight_model();
        let mut best = (0.0, [0.0; 6], 0.0, 0.0);
        for i in 0..36 {
            for j in 0..24 {
                for h in 0..24 {
                    let q = [
                        0.0,
                        -3.14 + 0.09 * i as f64,
                        -1.5 + 0.13 * j as f64,
                        -3.0 + 0.26 * h as f64,
                        -pi / 2.0,
                        0.0,
                    ];
                    let p = grip_position(&q);
                    if p.z < 0.25 {
                        continue;
                    }
                    let jac = space_jacobian(&q);
                    let qd = Vector6::new(0.0, 0.95 * lim[1], 0.95 * lim[2], 0.95 * lim[3], 0.0, 0.0);
                    let tw = jac * qd;
                    let w = Vector3::new(tw[0], tw[1], tw[2]);
                    let v = Vector3::new(tw[3], tw[4], tw[5]) + w.cross(&p);
                    if v.x <= 0.0 {
                        continue;
                    }
                    let s = BallState {
                        pos: p,
                        vel: v,
                        omega: w,
                    };
                    if let Some((c, _)) = fm.cross_descending(&s, 0.11, 2e-3, 3.0) {
                        let range = c.pos.x;
                        let entry = (-c.vel.z).atan2(c.vel.xy().norm()).to_degrees();
                        if range > best.0 && entry > 35.0 {
                            best = (range, q, entry, v.norm());
                        }
                    }
                }
            }
        }
        println!(
            "{kind:?}: max range {:.3} m (entry {:.1} deg, speed {:.2} m/s) at q {:.2?}",
            best.0, best.2, best.3, best.1
        );
    }
}
