//! Steps that may leave MuJoCo's collision test out. The test bounds and
//! sorts every geom and tests each pair whose masks let it touch, at every
//! force evaluation (four a step under RK4): a quarter of a step of the
//! brain's imagined swings, where the held ball is far above the table and
//! the other one out of reach until the hand lets go. In these scenes only a
//! ball takes part in a contact (every other pair's masks rule it out,
//! checked at load: [`ContactReach::of`]), so while every ball is farther
//! from all it may touch than both can travel within the step, the test
//! would find nothing; the step then leaves it out
//! ([`crate::mujoco::Simulation::step_leaving_out`]) and is the whole one's
//! bit for bit (`tests/physics.rs`). In the world a ball rests on the table
//! at nearly every step, so there the test runs; but it need not bound and
//! pair the geoms that are apart from every ball (the arm away from them,
//! the table's legs, the floor), and the step leaves those out of it
//! ([`ContactReach::untouched`]), again bit for bit.

use crate::mujoco::{ElementId, GeomId, JointId, JointKind, Model, Simulation};
use nalgebra::Vector3;

/// Whether a step may leave the collision test, or geoms from it, out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactStepping {
    /// The test left out while every ball is apart from all it may touch,
    /// and else the geoms apart from every ball.
    #[default]
    LeftOutWhileApart,
    /// In every step (the reference the other is measured against).
    Always,
}

/// How far (m) beyond their bounding spheres, margins and their travel over
/// two steps a ball and a geom must lie for a step to leave the test out.
/// The positions are those the last step started from (two steps before the
/// end of the next), and the speeds those at its end; the guard covers what
/// the speeds can change within two steps (25 m/s, where gravity adds 2 cm/s
/// and the servos' torques less than 1 m/s).
pub const CONTACT_GUARD: f64 = 0.05;

/// A geom as the test sees it.
#[derive(Debug, Clone, Copy)]
struct Reach {
    geom: GeomId,
    shape: Shape,
    /// Margin, plus the bounding radius of a [`Shape::Round`] geom (m).
    radius: f64,
    /// On a body that moves (then it travels at most the arm's bound).
    moving: bool,
}

/// How the test measures a distance to a geom.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// An infinite half-space below its z axis.
    Plane,
    /// A box of these half-lengths (the table's top: its bounding sphere,
    /// a metre across, would hold every ball above it).
    Box(Vector3<f64>),
    /// Anything else, by its bounding sphere.
    Round,
}

impl Reach {
    /// How far `point` lies outside the geom's shape (its bounding sphere
    /// for a round one, less `radius`).
    fn distance(&self, sim: &Simulation, point: &Vector3<f64>) -> f64 {
        let d = point - sim.geom_position(self.geom);
        match self.shape {
            Shape::Plane => sim.geom_rotation(self.geom).column(2).dot(&d),
            Shape::Box(half) => {
                let local = sim.geom_rotation(self.geom).tr_mul(&d);
                local.abs().zip_map(&half, |x, h| (x - h).max(0.0)).norm()
            }
            Shape::Round => d.norm(),
        }
    }
}

/// What the test needs of a model, found once at load.
#[derive(Debug, Clone)]
pub struct ContactReach {
    balls: Vec<Reach>,
    /// Every other geom that a ball's masks may let it touch (the fixed tail
    /// left to [`super::stepping::RackStepping`] where it is the rack).
    others: Vec<Reach>,
    /// The moving non-ball bodies' joints: each one's velocity address and
    /// the farthest any point of their geoms can lie from its axis (a
    /// hinge), or 1 (a slide): the points' speed is at most the sum of the
    /// joint speeds times these.
    levers: Vec<(usize, f64)>,
}

/// Whether masks (contype, conaffinity) let two geoms touch, as MuJoCo
/// pairs them.
pub fn masks_touch((ta, aa): (i32, i32), (tb, ab): (i32, i32)) -> bool {
    ta & ab != 0 || tb & aa != 0
}

impl ContactReach {
    /// The test for `model`, whose balls' geoms are `balls`, the geoms from
    /// `first_left_out` on (the rack) left to the rack's own test. `None`
    /// where two geoms other than a ball's could touch (a moving one and
    /// another), a plane moves, or a moving body other than a ball's turns
    /// on a ball or free joint: the arm's speed bound is for hinges and
    /// slides.
    pub fn of(model: &Model, balls: &[GeomId], first_left_out: Option<usize>) -> Option<ContactReach> {
        let end = first_left_out.unwrap_or(model.ngeom());
        let reach = |g: GeomId| {
            let shape = if model.geom_is_plane(g) {
                Shape::Plane
            } else if model.geom_is_box(g) {
                Shape::Box(Vector3::from(model.geom_size(g)))
            } else {
                Shape::Round
            };
            let round = if shape == Shape::Round {
                model.geom_bounding_radius(g)
            } else {
                0.0
            };
            Reach {
                geom: g,
                shape,
                radius: round + model.geom_margin(g),
                moving: !model.body_is_fixed(model.geom_body(g)),
            }
        };
        let others: Vec<Reach> = (0..end)
            .map(GeomId::from_index)
            .filter(|g| !balls.contains(g))
            .map(reach)
            .collect();
        let pairs_touch = others.iter().enumerate().any(|(i, a)| {
            others[i + 1..].iter().any(|b| {
                (a.moving || b.moving)
                    && model.geom_body(a.geom) != model.geom_body(b.geom)
                    && masks_touch(model.geom_collision(a.geom), model.geom_collision(b.geom))
            })
        });
        // A moving plane's far points could move at any speed.
        let moving_plane = others.iter().any(|o| o.moving && o.shape == Shape::Plane);
        if pairs_touch || moving_plane {
            return None;
        }
        Some(ContactReach {
            balls: balls.iter().map(|&g| reach(g)).collect(),
            levers: levers(model, balls, &others)?,
            others,
        })
    }

    /// Writes to `out` every geom other than the balls' that is apart from
    /// each ball its masks let touch it within the next step, `speeds`
    /// being the balls' (centre plus surface from the spin, m/s): the
    /// collision test may leave those out (the arm far from the balls, the
    /// table's legs and the floor) and finds the same contacts. Returns
    /// whether every ball is apart from all it may touch, the other balls
    /// too: then the test would find no contact at all.
    pub fn untouched(&self, sim: &Simulation, speeds: &[f64], out: &mut Vec<GeomId>) -> bool {
        let m = sim.model();
        let (travel, arm) = self.travel(sim);
        let gap = |i: usize| gap(&self.balls[i], speeds[i], travel);
        out.clear();
        out.extend(
            self.others
                .iter()
                .filter(|o| {
                    let masks = m.geom_collision(o.geom);
                    self.balls.iter().enumerate().all(|(i, b)| {
                        !masks_touch(masks, m.geom_collision(b.geom))
                            || apart_from(sim, &sim.geom_position(b.geom), gap(i), arm, std::iter::once(*o))
                    })
                })
                .map(|o| o.geom),
        );
        let balls_apart = (0..self.balls.len()).all(|i| {
            let (ball, masks) = (&self.balls[i], m.geom_collision(self.balls[i].geom));
            let centre = sim.geom_position(ball.geom);
            (i + 1..self.balls.len()).all(|j| {
                let b = &self.balls[j];
                !masks_touch(masks, m.geom_collision(b.geom))
                    || (sim.geom_position(b.geom) - centre).norm() > gap(i) + b.radius + travel * speeds[j]
            })
        });
        balls_apart && out.len() == self.others.len()
    }

    /// Whether ball `i`, moving at `speed`, is apart from every moving geom
    /// but the balls' (the arm's and the hand's) within the next step,
    /// whatever its masks.
    pub fn apart_from_arm(&self, sim: &Simulation, i: usize, speed: f64) -> bool {
        let (travel, arm) = self.travel(sim);
        let ball = &self.balls[i];
        let moving = self.others.iter().filter(|o| o.moving);
        apart_from(
            sim,
            &sim.geom_position(ball.geom),
            gap(ball, speed, travel),
            arm,
            moving,
        )
    }

    /// The time the positions are checked over (two steps: s), and how far
    /// the arm's points can travel in it (m).
    fn travel(&self, sim: &Simulation) -> (f64, f64) {
        let travel = 2.0 * sim.model().timestep();
        (travel, travel * self.arm_speed(sim))
    }

    /// A bound on the speed of any point of the moving non-ball geoms.
    fn arm_speed(&self, sim: &Simulation) -> f64 {
        let qvel = sim.qvel();
        self.levers
            .iter()
            .map(|&(dof, lever)| qvel[dof].abs() * lever)
            .sum()
    }
}

/// How far beyond its own surface a ball moving at `speed` must be from a
/// geom over `travel` s: the guard and its travel.
fn gap(ball: &Reach, speed: f64, travel: f64) -> f64 {
    ball.radius + CONTACT_GUARD + travel * speed
}

/// Whether a sphere about `centre` of radius `gap` is apart from each of
/// `geoms`, a moving one by `arm` more.
fn apart_from<'r>(
    sim: &Simulation,
    centre: &Vector3<f64>,
    gap: f64,
    arm: f64,
    mut geoms: impl Iterator<Item = &'r Reach>,
) -> bool {
    geoms.all(|o| o.distance(sim, centre) > gap + o.radius + if o.moving { arm } else { 0.0 })
}

/// Each moving non-ball body's joint, with its lever ([`ContactReach`]);
/// `None` for a ball or free joint among them.
fn levers(model: &Model, balls: &[GeomId], others: &[Reach]) -> Option<Vec<(usize, f64)>> {
    let ball_bodies: Vec<_> = balls.iter().map(|&g| model.geom_body(g)).collect();
    let norm = |v: [f64; 3]| Vector3::from(v).norm();
    let mut levers = Vec::new();
    for j in (0..model.njnt()).map(JointId::from_index) {
        let body = model.joint_body(j);
        if ball_bodies.contains(&body) {
            continue;
        }
        let lever = match model.joint_kind(j)? {
            JointKind::Slide => 1.0,
            JointKind::Hinge => {
                // The farthest point below the joint: along the chain from
                // each geom's body up to the joint's, every body's offset and
                // twice its joints' anchors (a hinge turns its body's origin
                // about the anchor), then the geom's own offset and reach.
                let below = |g: &Reach| {
                    let mut b = model.geom_body(g.geom);
                    let mut length = norm(model.geom_offset(g.geom)) + model.geom_bounding_radius(g.geom);
                    while b != body {
                        if b.index() == 0 {
                            return 0.0; // not below this joint
                        }
                        length += norm(model.body_offset(b)) + 2.0 * anchors(model, b);
                        b = model.body_parent(b);
                    }
                    length + norm(model.joint_offset(j))
                };
                others.iter().filter(|g| g.moving).map(below).fold(0.0, f64::max)
            }
            JointKind::Ball | JointKind::Free => return None,
        };
        levers.push((model.joint_dof_adr(j), lever));
    }
    Some(levers)
}

/// The summed distances of a body's joints' anchors from its origin.
fn anchors(model: &Model, b: crate::mujoco::BodyId) -> f64 {
    (0..model.njnt())
        .map(JointId::from_index)
        .filter(|&j| model.joint_body(j) == b)
        .map(|j| Vector3::from(model.joint_offset(j)).norm())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_touch_as_mujoco_pairs_them() {
        // A free ball (1, 3) touches the scene (1, 0) and the robot (2, 0);
        // a held one (1, 1) only the scene; the scene and the robot never
        // touch each other.
        assert!(masks_touch((1, 3), (1, 0)));
        assert!(masks_touch((1, 3), (2, 0)));
        assert!(masks_touch((1, 1), (1, 0)));
        assert!(!masks_touch((1, 1), (2, 0)));
        assert!(!masks_touch((1, 0), (2, 0)));
        assert!(!masks_touch((2, 0), (2, 0)));
    }
}
