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

/// Horizontal distance from `p` to cup `k`'s centre.
pub fn distance_to_cup(scene: &Scene, k: usize, p: &Vector3<f64>) -> f64 {
    let rim = scene.sim.site_pose(scene.ids.cups[k].rim).translation.vector;
    ((p.x - rim.x).powi(2) + (p.y - rim.y).powi(2)).sqrt()
}
