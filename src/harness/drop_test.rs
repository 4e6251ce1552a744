//! The drop test (world side): a ball let go at rest above the table, above
//! the top edge of a cup's wall, or above the liquid in a cup, and how high
//! its first bounce comes back; plus the impact probe behind the restitution
//! sweep (`tests/contacts.rs`, README "Contacts").
//!
//! Heights are measured from the ball's bottom to the surface. The contact
//! parameters themselves live in `mjcf/contacts_seed.xml` and
//! `mjcf/contacts_pingpong.xml`.

use crate::error::{Error, Result, ensure_argument};
use crate::mujoco::GeomId;
use crate::plant::{BallKind, Scene};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// What the ball is dropped onto.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// The table top, well away from the robot and the cups.
    Table,
    /// The top edge of the wall of cup [`DROP_CUP`] that faces the robot.
    Rim,
    /// The liquid in cup [`DROP_CUP`], dropped on the cup's axis.
    Liquid,
}

/// The ITTF drop height (Handbook 2.1.3: a standard ball dropped from 30 cm
/// bounces about 23 cm; the ball standard drops from 305 mm).
pub const DEFAULT_HEIGHT_M: f64 = 0.305;
/// The highest drop [`drop_test`] accepts.
pub const MAX_HEIGHT_M: f64 = 5.0;
/// The cup that the rim and liquid drops use (the apex, nearest the robot).
pub const DROP_CUP: usize = 0;
/// Where on the table the table drop happens (x, y), m: 0.2 m clear of the
/// cups and out of the arm's way.
pub const TABLE_SPOT: [f64; 2] = [1.0, -0.3];

/// The outcome of one drop (`beerpong drop-test --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DropReport {
    pub ball: BallKind,
    pub surface: Surface,
    /// Drop height, ball bottom above the surface, m.
    pub drop_m: f64,
    /// Apex of the first bounce, ball bottom above the surface, m (0 when
    /// the ball never leaves the surface again).
    pub rebound_m: f64,
    /// Apparent coefficient of restitution, `sqrt(rebound / drop)` (air drag
    /// included, as in a real drop test).
    pub e: f64,
}

impl std::fmt::Display for DropReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:?} ball onto the {:?}: dropped {:.3} m, rebounds {:.4} m, e = {:.3}",
            self.ball, self.surface, self.drop_m, self.rebound_m, self.e
        )
    }
}

/// `Ok(())` for a drop height the test accepts: finite, 0 < H ≤ 5 m.
pub fn check_height(height_m: f64) -> Result<()> {
    ensure_argument(
        height_m.is_finite() && height_m > 0.0 && height_m <= MAX_HEIGHT_M,
        "height",
        height_m,
        "a finite drop height in metres, 0 < H <= 5",
    )
}

/// Drops ball 0 of the stock scene for `ball` from `height_m` (ball bottom
/// above the surface) onto `surface` and reports the first rebound.
pub fn drop_test(ball: BallKind, surface: Surface, height_m: f64) -> Result<DropReport> {
    check_height(height_m)?;
    let mut scene = Scene::load(ball)?;
    drop_test_in(&mut scene, surface, height_m)
}

/// [`drop_test`] in a given scene (reset first; any scene that follows the
/// stock naming, e.g. one with other contact parameters).
pub fn drop_test_in(scene: &mut Scene, surface: Surface, height_m: f64) -> Result<DropReport> {
    check_height(height_m)?;
    scene.reset()?;
    let target = Target::of(scene, surface)?;
    let r = ball_radius(scene);
    let z0 = target.point.z;
    let start = target.point + Vector3::new(0.0, 0.0, height_m + r);
    scene.place_ball(0, start)?;
    let g = scene.sim.model().options().gravity[2].abs().max(1.0);
    let dt = scene.sim.model().timestep();
    // Down, back up and a margin: air only shortens both.
    let fall = (2.0 * height_m / g).sqrt();
    let max_steps = ((3.0 * fall + 2.0) / dt).ceil() as usize;
    let (qa, da) = ball_adr(scene);
    let mut rising = false;
    let mut apex = f64::NEG_INFINITY;
    for _ in 0..max_steps {
        scene.sim.step()?;
        let z = scene.sim.qpos()[qa + 2];
        let vz = scene.sim.qvel()[da + 2];
        if !rising {
            // Only a contact turns a falling ball around.
            rising = vz > 0.0;
        }
        if rising {
            apex = apex.max(z);
            if vz <= 0.0 {
                break;
            }
        }
    }
    let rebound_m = if apex.is_finite() {
        (apex - r - z0).max(0.0)
    } else {
        0.0
    };
    Ok(DropReport {
        ball: scene.ball_kind,
        surface,
        drop_m: height_m,
        rebound_m,
        e: (rebound_m / height_m).sqrt(),
    })
}

/// A flat patch of a surface the ball can be aimed at: a face of one box
/// or cylinder geom.
#[derive(Debug, Clone)]
pub struct Target {
    /// A point on the surface.
    pub point: Vector3<f64>,
    /// Outward unit normal there.
    pub normal: Vector3<f64>,
    /// A unit tangent: the direction an oblique impact moves along.
    pub tangent: Vector3<f64>,
    /// The geom whose face this is.
    pub geom: GeomId,
    shape: Shape,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    /// size = half-extents.
    Box,
    /// size = (radius, half-height), upright.
    Cylinder,
}

impl Target {
    /// The drop spot of a [`Surface`]: the normal points up; an oblique
    /// impact moves along +x (away from the robot; into the cup for the rim).
    pub fn of(scene: &Scene, surface: Surface) -> Result<Target> {
        let (geom, shape, xy) = match surface {
            Surface::Table => (scene.ids.table_top, Shape::Box, Some(TABLE_SPOT)),
            Surface::Rim => (front_wall(scene, DROP_CUP)?, Shape::Box, None),
            Surface::Liquid => {
                let liquid = scene.sim.model().geom(&format!("cup{DROP_CUP}_liquid"))?;
                (liquid, Shape::Cylinder, None)
            }
        };
        let c = scene.sim.geom_pose(geom).translation.vector;
        let size = scene.sim.model().geom_size(geom);
        let half_height = match shape {
            Shape::Box => size[2],
            Shape::Cylinder => size[1],
        };
        let [x, y] = xy.unwrap_or([c.x, c.y]);
        Ok(Target {
            point: Vector3::new(x, y, c.z + half_height),
            normal: Vector3::z(),
            tangent: Vector3::x(),
            geom,
            shape,
        })
    }

    /// The outer face of the wall of `cup` that faces the robot, half-way
    /// up: the normal points towards the robot (-x); an oblique impact moves
    /// down the wall (-z), as a falling ball does.
    pub fn cup_wall_outside(scene: &Scene, cup: usize) -> Result<Target> {
        let wall = front_wall(scene, cup)?;
        let pose = scene.sim.geom_pose(wall);
        let half = scene.sim.model().geom_size(wall);
        // The box's local x is the wall's thickness, pointing out of the cup.
        let normal = pose.rotation * Vector3::x();
        Ok(Target {
            point: pose.translation.vector + normal * half[0],
            normal,
            tangent: -Vector3::z(),
            geom: wall,
            shape: Shape::Box,
        })
    }

    /// How deep a sphere of radius `r` centred at `c` reaches into the
    /// target's geom (negative: the gap).
    pub fn depth(&self, scene: &Scene, c: &Vector3<f64>, r: f64) -> f64 {
        let pose = scene.sim.geom_pose(self.geom);
        let s = scene.sim.model().geom_size(self.geom);
        let l = pose.inverse_transform_point(&nalgebra::Point3::from(*c)).coords;
        let (nearest, inside) = match self.shape {
            Shape::Box => {
                let n = Vector3::new(
                    l.x.clamp(-s[0], s[0]),
                    l.y.clamp(-s[1], s[1]),
                    l.z.clamp(-s[2], s[2]),
                );
                let inside = (0..3).map(|i| s[i] - l[i].abs()).fold(f64::INFINITY, f64::min);
                (n, inside)
            }
            Shape::Cylinder => {
                let rho = l.xy().norm();
                let k = if rho > s[0] { s[0] / rho } else { 1.0 };
                let n = Vector3::new(l.x * k, l.y * k, l.z.clamp(-s[1], s[1]));
                (n, (s[0] - rho).min(s[1] - l.z.abs()))
            }
        };
        if inside > 0.0 {
            r + inside
        } else {
            r - (l - nearest).norm()
        }
    }
}

/// One impact of ball 0 on a [`Target`], air off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Impact {
    /// Speed just before the contact, m/s.
    pub speed_in: f64,
    /// Angle of the incoming velocity from the surface normal, degrees.
    pub angle_deg: f64,
    /// Normal coefficient of restitution `v_n,out / v_n,in` (0 when the ball
    /// does not come off within 0.5 s; below 0 when it slides off the far
    /// edge of a narrow face, as on a rim's 3 mm top).
    pub e_normal: f64,
    /// Tangential velocity of the centre after / before (oblique only).
    pub tangential_ratio: f64,
    /// Total mechanical energy after / before (translation, spin and
    /// height): must not exceed 1.
    pub energy_ratio: f64,
    /// Steps the ball spent in the surface.
    pub contact_steps: usize,
    /// Deepest penetration, m.
    pub max_penetration_m: f64,
}

/// Throws ball 0 at `target` with `speed` m/s at `angle_deg` from the
/// normal (along the target's tangent) and measures the bounce. The ball
/// starts without spin 1 mm from the surface plus `phase` (0..1) of one
/// step's travel, so that `phase` sets where within a time step the contact
/// begins; air is switched off so that only the contact changes the ball's
/// energy.
pub fn impact_in(
    scene: &mut Scene,
    target: &Target,
    speed: f64,
    angle_deg: f64,
    phase: f64,
) -> Result<Impact> {
    ensure_argument(
        speed.is_finite() && speed > 0.0,
        "speed",
        speed,
        "a finite speed above 0 m/s",
    )?;
    ensure_argument(
        (0.0..90.0).contains(&angle_deg),
        "angle",
        angle_deg,
        "an angle from the normal in [0, 90) degrees",
    )?;
    ensure_argument(
        (0.0..1.0).contains(&phase),
        "phase",
        phase,
        "a fraction of a time step in [0, 1)",
    )?;
    let stock = scene.sim.options();
    let mut still = stock;
    still.density = 0.0;
    still.viscosity = 0.0;
    scene.sim.set_options(&still)?;
    let impact = impact_without_air(scene, target, speed, angle_deg, phase);
    scene.sim.set_options(&stock)?;
    impact
}

fn impact_without_air(
    scene: &mut Scene,
    target: &Target,
    speed: f64,
    angle_deg: f64,
    phase: f64,
) -> Result<Impact> {
    scene.reset()?;
    let r = ball_radius(scene);
    let n = target.normal;
    let a = angle_deg.to_radians();
    let v0 = speed * (-a.cos() * n + a.sin() * target.tangent);
    let dt = scene.sim.model().timestep();
    let gap = 1e-3 + phase * speed * a.cos() * dt;
    let start = target.point + n * (r + gap) - target.tangent * (gap * a.tan());
    scene.place_ball(0, start)?;
    scene.set_ball_velocity(0, v0);
    let m = scene.sim.model();
    let mass = m.body_mass(scene.ids.balls[0].body);
    let inertia = m.body_inertia(scene.ids.balls[0].body)[0];
    let g = -m.options().gravity[2];
    let (qa, da) = ball_adr(scene);
    let state = |s: &Scene| {
        let q = s.sim.qpos();
        let v = s.sim.qvel();
        let p = Vector3::new(q[qa], q[qa + 1], q[qa + 2]);
        let vel = Vector3::new(v[da], v[da + 1], v[da + 2]);
        let w = Vector3::new(v[da + 3], v[da + 4], v[da + 5]);
        let energy = 0.5 * mass * vel.norm_squared() + 0.5 * inertia * w.norm_squared() + mass * g * p.z;
        (p, vel, energy)
    };
    let (_, mut vel, mut energy) = state(scene);
    let mut before = None;
    let mut after = None;
    let mut contact_steps = 0;
    let mut max_depth: f64 = 0.0;
    for _ in 0..(0.5 / dt) as usize {
        let prev = (vel, energy);
        scene.sim.step()?;
        let p;
        (p, vel, energy) = state(scene);
        let d = target.depth(scene, &p, r);
        if d > 0.0 {
            before.get_or_insert(prev);
            contact_steps += 1;
            max_depth = max_depth.max(d);
        } else if before.is_some() {
            after = Some((vel, energy));
            break;
        }
    }
    let (v_in, e_in) = before.unwrap_or((v0, energy));
    let (v_out, e_out) = after.unwrap_or((vel, energy));
    // Potential energy relative to the impact height, so that the ratio is
    // one of kinetic energies when the ball leaves where it arrived.
    let pe0 = mass * g * (target.point.z + n.z * r);
    let vn_in = -v_in.dot(&n);
    let vt = |v: &Vector3<f64>| v.dot(&target.tangent);
    Ok(Impact {
        speed_in: v_in.norm(),
        angle_deg,
        e_normal: if after.is_some() {
            v_out.dot(&n) / vn_in
        } else {
            0.0
        },
        tangential_ratio: if vt(&v_in).abs() > 1e-3 * speed {
            vt(&v_out) / vt(&v_in)
        } else {
            0.0
        },
        energy_ratio: (e_out - pe0) / (e_in - pe0),
        contact_steps,
        max_penetration_m: max_depth,
    })
}

fn ball_radius(scene: &Scene) -> f64 {
    scene.sim.model().geom_size(scene.ids.balls[0].geom)[0]
}

fn ball_adr(scene: &Scene) -> (usize, usize) {
    let j = scene.ids.balls[0].joint;
    let m = scene.sim.model();
    (m.joint_qpos_adr(j), m.joint_dof_adr(j))
}

/// The wall segment of `cup` nearest the robot (smallest x).
fn front_wall(scene: &Scene, cup: usize) -> Result<GeomId> {
    crate::plant::check_cup(cup, scene.ids.cups.len())?;
    let m = scene.sim.model();
    let prefix = format!("cup{cup}_wall");
    m.geoms()
        .filter(|&g| m.name(g).is_some_and(|n| n.starts_with(&prefix)))
        .min_by(|&a, &b| {
            let xa = scene.sim.geom_pose(a).translation.vector.x;
            let xb = scene.sim.geom_pose(b).translation.vector.x;
            xa.total_cmp(&xb)
        })
        .ok_or(Error::UnknownName {
            kind: "geom",
            name: format!("{prefix}*"),
        })
}
