//! Where a ball ended up: inside which cup, if any. Uses the known static
//! scene (cup poses and dimensions from the model) and a ball position.

use crate::plant::Scene;
use nalgebra::Vector3;

/// The cup whose volume (below the rim, within the wall) contains `p`: the
/// inner radius of the wall at `p`'s height (the wall leans out from the
/// base to the rim).
pub fn cup_containing(scene: &Scene, p: &Vector3<f64>) -> Option<usize> {
    let c = scene.layout.table.cup();
    (0..scene.ids.cups.len()).find(|&k| {
        let cup = &scene.ids.cups[k];
        let base = scene.sim.site_pose(cup.base).translation.vector;
        let rim = scene.sim.site_pose(cup.rim).translation.vector;
        let radial = ((p.x - base.x).powi(2) + (p.y - base.y).powi(2)).sqrt();
        let s = ((p.z - base.z) / (rim.z - base.z)).clamp(0.0, 1.0);
        let inner = c.base_radius + s * (c.rim_radius - c.base_radius) - c.wall;
        radial < inner && p.z > base.z && p.z < rim.z
    })
}

/// The cup that holds ball `ball` for good: the ball is inside it (as
/// [`cup_containing`]) with less energy (kinetic, of its flight and its
/// spin, per kilogram) than half of what climbing to the rim's height
/// takes. The walls, the bottom and the liquid only take energy away, and
/// what their soft contacts store while pressed (millimetres) is a small
/// part of that half; so the ball can no longer leave, and a referee can
/// call the cup made without watching it settle (a seed ball sinks
/// through the liquid for a second).
pub fn cup_holding(scene: &Scene, ball: usize) -> Option<usize> {
    let [p, v, w] = scene.ball_joint_state(ball);
    let k = cup_containing(scene, &p)?;
    let rim = scene.sim.site_pose(scene.ids.cups[k].rim).translation.vector;
    let m = scene.sim.model();
    let body = scene.ids.balls[ball].body;
    let spin = m.body_inertia(body)[0] / m.body_mass(body) * w.norm_squared();
    let energy = 0.5 * (v.norm_squared() + spin);
    let gravity = -m.options().gravity[2];
    (energy < 0.5 * gravity * (rim.z - p.z)).then_some(k)
}

/// Horizontal distance from `p` to cup `k`'s centre.
pub fn distance_to_cup(scene: &Scene, k: usize, p: &Vector3<f64>) -> f64 {
    let rim = scene.sim.site_pose(scene.ids.cups[k].rim).translation.vector;
    ((p.x - rim.x).powi(2) + (p.y - rim.y).powi(2)).sqrt()
}
