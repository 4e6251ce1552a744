//! The beer-pong scene: which MJCF file to load and the named elements the
//! rest of the program uses (joints, actuators, sites, balls, cups, cameras).

pub mod contacts;
pub mod equipment;
pub mod gripper;
pub mod mjcf;
pub mod stepping;

use crate::error::{Error, Result};
use crate::mujoco::{ActuatorId, BodyId, CameraId, EqualityId, GeomId, JointId, Model, Simulation, SiteId};
use std::path::Path;

/// Which ball the scene uses.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum BallKind {
    /// The seed report's ball: 50 mm, 65.45 g, solid.
    #[default]
    Seed,
    /// A regulation ping-pong ball: 40 mm, 2.7 g, hollow shell.
    Pingpong,
}

impl BallKind {
    /// The name of the top-level scene file for this ball (in the scene
    /// tree, [`mjcf::MjcfSource`]).
    pub fn scene_file(self) -> &'static str {
        match self {
            BallKind::Seed => "scene.xml",
            BallKind::Pingpong => "scene_pingpong.xml",
        }
    }

    /// Nominal radius in metres (known to the robot: it is part of the task).
    pub fn radius(self) -> f64 {
        match self {
            BallKind::Seed => 0.025,
            BallKind::Pingpong => 0.020,
        }
    }
}

/// Names of the UR3's joints, base to wrist; the velocity actuators carry the same names.
pub const ARM_JOINTS: [&str; 6] = [
    "shoulder_pan",
    "shoulder_lift",
    "elbow",
    "wrist_1",
    "wrist_2",
    "wrist_3",
];
/// Names of the finger joints and their position actuators.
pub const FINGERS: [&str; 3] = ["finger_1", "finger_2", "finger_3"];
/// Number of cups of the seed's rack (3-2-1).
pub const SEED_RACK_CUPS: usize = 6;
/// Number of balls.
pub const NUM_BALLS: usize = 2;

/// Where the arm is left standing when a program starts: upright, the
/// shoulder lifted a quarter turn and wrist 1 back a quarter turn, as the
/// operator's manual has it. The world starts its episodes there
/// (`world::placement::HOME_POSE`) and the brain is told it
/// (`brain::knowledge::READY_POSE`), so both name this one pose.
pub const READY_POSE: [f64; 6] = [
    0.0,
    -std::f64::consts::FRAC_PI_2,
    0.0,
    -std::f64::consts::FRAC_PI_2,
    0.0,
    0.0,
];

/// Checks a cup index (0 = apex, up to `count - 1`) against a rack of
/// `count` cups: the one check for targets, from the command line to the
/// throw planners.
pub fn check_cup(cup: usize, count: usize) -> Result<usize> {
    if cup < count {
        Ok(cup)
    } else {
        Err(Error::UnknownCup { cup, count })
    }
}

/// A ball of the scene.
#[derive(Debug, Clone, Copy)]
pub struct Ball {
    pub body: BodyId,
    pub geom: GeomId,
    pub joint: JointId,
}

/// A cup of the scene.
#[derive(Debug, Clone, Copy)]
pub struct Cup {
    /// Site at the centre of the cup's bottom (on the table top).
    pub base: SiteId,
    /// Site at the rim centre.
    pub rim: SiteId,
}

/// Ids of the named elements, looked up once; fails with the missing name.
#[derive(Debug, Clone)]
pub struct SceneIds {
    pub arm_joints: [JointId; 6],
    pub arm_actuators: [ActuatorId; 6],
    pub finger_joints: [JointId; 3],
    pub finger_actuators: [ActuatorId; 3],
    pub ee: SiteId,
    pub grip: SiteId,
    pub hand: BodyId,
    pub grasp: EqualityId,
    pub balls: [Ball; NUM_BALLS],
    /// The cups, `cup0` on (as many as the model names).
    pub cups: Vec<Cup>,
    pub table_top: GeomId,
    pub overhead: CameraId,
    pub broadcast: CameraId,
}

impl SceneIds {
    pub fn lookup(m: &Model) -> Result<SceneIds> {
        let arr6 = |f: &dyn Fn(&str) -> Result<JointId>| -> Result<[JointId; 6]> {
            let v: Vec<_> = ARM_JOINTS.iter().map(|n| f(n)).collect::<Result<_>>()?;
            Ok([v[0], v[1], v[2], v[3], v[4], v[5]])
        };
        let arm_joints = arr6(&|n| m.joint(n))?;
        let a: Vec<_> = ARM_JOINTS.iter().map(|n| m.actuator(n)).collect::<Result<_>>()?;
        let fj: Vec<_> = FINGERS.iter().map(|n| m.joint(n)).collect::<Result<_>>()?;
        let fa: Vec<_> = FINGERS.iter().map(|n| m.actuator(n)).collect::<Result<_>>()?;
        let ball = |i: usize| -> Result<Ball> {
            let name = format!("ball{i}");
            Ok(Ball {
                body: m.body(&name)?,
                geom: m.geom(&name)?,
                joint: m.joint(&name)?,
            })
        };
        let cup = |i: usize| -> Option<Result<Cup>> {
            let rim = m.site(&format!("cup{i}_rim")).ok()?;
            Some(m.site(&format!("cup{i}_base")).map(|base| Cup { base, rim }))
        };
        let cups = (0..).map_while(cup).collect::<Result<Vec<_>>>()?;
        Ok(SceneIds {
            arm_joints,
            arm_actuators: [a[0], a[1], a[2], a[3], a[4], a[5]],
            finger_joints: [fj[0], fj[1], fj[2]],
            finger_actuators: [fa[0], fa[1], fa[2]],
            ee: m.site("ee")?,
            grip: m.site("grip")?,
            hand: m.body("hand")?,
            grasp: m.equality("grasp")?,
            balls: [ball(0)?, ball(1)?],
            cups,
            table_top: m.geom("table_top")?,
            overhead: m.camera("overhead")?,
            broadcast: m.camera("broadcast")?,
        })
    }
}

/// The simulated world: the simulation plus the ids of its named elements.
#[derive(Debug)]
pub struct Scene {
    pub sim: Simulation,
    pub ids: SceneIds,
    pub ball_kind: BallKind,
    /// The hand's grip mechanics (world side).
    pub gripper: crate::plant::gripper::Gripper,
    /// Which world the episodes run in (nominal, or drawn per seed).
    pub world: crate::world::uncertainty::WorldSpec,
    /// What the last set-up drew (`None` in the nominal world).
    pub drawn: Option<crate::world::uncertainty::WorldDraw>,
    /// The stock values the draws start from.
    pub nominal: crate::world::uncertainty::Nominal,
    /// The table and rack the scene was assembled for.
    pub layout: crate::layout::Layout,
    /// How each step chooses its integrator.
    pub stepping: stepping::Stepping,
    /// Whether a step may leave the rack out.
    pub rack_stepping: stepping::RackStepping,
    /// Whether the model's fixed tail is a rack that only balls can touch
    /// ([`stepping::only_balls_reach`]), so that a step may leave it out.
    rack_is_tail: bool,
    /// Whether a step may leave the collision test out.
    pub contact_stepping: contacts::ContactStepping,
    /// The test of whether it may (`None`: it never may), made for the
    /// model's values as they were after this many changes
    /// ([`Simulation::model_changes`]).
    contact_reach: (u64, Option<contacts::ContactReach>),
    /// The geoms the next step leaves out of the collision test (kept for
    /// their allocation).
    untouched: Vec<GeomId>,
    /// The model's own integrator, which a loose ball flies under.
    accurate_integrator: crate::mujoco::Integrator,
    /// Which balls are loose.
    looseness: [stepping::Looseness; NUM_BALLS],
}

/// The world's model for a ball and a layout, assembled from the scene tree
/// in use ([`mjcf::MjcfSource::current`]).
pub fn world_model(ball_kind: BallKind, layout: crate::layout::Layout) -> Result<Model> {
    let source = mjcf::MjcfSource::current();
    equipment::load(&source, ball_kind, layout, equipment::Side::World)
}

/// Sets the masses of the bodies that never move (the cups) to zero.
/// MuJoCo 2.2 computes the air's force on every body with mass, moving or
/// not (its inertia-box model: the body's velocity and a Jacobian product
/// at every force evaluation, four a step under RK4); on a fixed body that
/// force is nil and acts on no joint, and a fixed tree's masses enter no
/// other computation of the steps. So the world steps bit for bit as with
/// its cups' masses (`tests/equipment.rs`), without the six or ten cups'
/// air.
fn massless_fixed_trees(model: &mut crate::mujoco::Model) -> Result<()> {
    for body in model.fixed_trees() {
        model.set_body_inertial(body, 0.0, [0.0; 3])?;
    }
    Ok(())
}

/// Whether `model`'s fixed tail holds geoms that only the balls can touch
/// (the rack's cups, last in the world's tree: `equipment::root_xml`).
fn rack_is_tail(model: &Model, ids: &SceneIds) -> bool {
    let Some(tail) = model.fixed_tail() else {
        return false;
    };
    use crate::mujoco::ElementId;
    let geoms = |range: std::ops::Range<usize>| range.map(GeomId::from_index);
    let tail_masks: Vec<_> = geoms(tail.first_geom..model.ngeom())
        .map(|g| model.geom_collision(g))
        .collect();
    let moving: Vec<_> = geoms(0..tail.first_geom)
        .filter(|&g| !model.body_is_fixed(model.geom_body(g)))
        .map(|g| (model.geom_collision(g), ids.balls.iter().any(|b| b.geom == g)))
        .collect();
    stepping::only_balls_reach(&tail_masks, &moving)
}

/// The collision test's reach for `model` ([`contacts::ContactReach::of`]),
/// the rack left to its own test where it is the model's tail.
fn contact_reach(model: &Model, ids: &SceneIds, rack_is_tail: bool) -> Option<contacts::ContactReach> {
    let tail = model.fixed_tail().filter(|_| rack_is_tail);
    let balls: Vec<GeomId> = ids.balls.iter().map(|b| b.geom).collect();
    contacts::ContactReach::of(model, &balls, tail.map(|t| t.first_geom))
}

/// Collision masks of a free ball and of a held one (see `mjcf/common.xml`).
const BALL_FREE_MASK: (i32, i32) = (1, 3);
const BALL_HELD_MASK: (i32, i32) = (1, 1);

impl Scene {
    /// Loads the stock scene for a ball.
    pub fn load(ball_kind: BallKind) -> Result<Scene> {
        Scene::load_layout(ball_kind, crate::layout::Layout::default())
    }

    /// Loads the world's scene for a ball and a layout, assembled from the
    /// scene tree in use ([`mjcf::MjcfSource::current`]).
    pub fn load_layout(ball_kind: BallKind, layout: crate::layout::Layout) -> Result<Scene> {
        let mut scene = Scene::from_model(world_model(ball_kind, layout)?, ball_kind)?;
        scene.layout = layout;
        Ok(scene)
    }

    /// Loads a scene file that follows the stock scene's naming.
    pub fn from_path(path: impl AsRef<Path>, ball_kind: BallKind) -> Result<Scene> {
        Scene::from_model(crate::mujoco::Model::from_xml(path)?, ball_kind)
    }

    /// A scene of a loaded model that follows the stock scene's naming.
    pub fn from_model(mut model: crate::mujoco::Model, ball_kind: BallKind) -> Result<Scene> {
        massless_fixed_trees(&mut model)?;
        let sim = Simulation::new(model)?;
        let ids = SceneIds::lookup(sim.model())?;
        let nominal = crate::world::uncertainty::Nominal::of(sim.model(), &ids);
        let accurate_integrator = sim.model().integrator();
        let rack_is_tail = rack_is_tail(sim.model(), &ids);
        let contact_reach = (
            sim.model_changes(),
            contact_reach(sim.model(), &ids, rack_is_tail),
        );
        Ok(Scene {
            sim,
            ids,
            ball_kind,
            gripper: crate::plant::gripper::Gripper::default(),
            world: Default::default(),
            drawn: None,
            nominal,
            layout: Default::default(),
            stepping: Default::default(),
            rack_stepping: Default::default(),
            rack_is_tail,
            contact_stepping: Default::default(),
            contact_reach,
            untouched: Vec::new(),
            accurate_integrator,
            looseness: Default::default(),
        })
    }

    /// An independent copy: its own model and state, the same values.
    pub fn try_clone(&self) -> Result<Scene> {
        let mut copy = Scene::from_model(self.sim.model().try_clone()?, self.ball_kind)?;
        copy.copy_from(self)?;
        Ok(copy)
    }

    /// Makes this scene a copy of `other` (of the same layout) in place:
    /// model values, state and the world's own bookkeeping, so that both
    /// step on identically.
    pub fn copy_from(&mut self, other: &Scene) -> Result<()> {
        self.sim.copy_from(&other.sim)?;
        // Named field by field: a field added to `Scene` must be copied here.
        let Scene {
            sim: _,
            ids,
            ball_kind,
            gripper,
            world,
            drawn,
            nominal,
            layout,
            stepping,
            rack_stepping,
            rack_is_tail,
            contact_stepping,
            contact_reach,
            untouched: _,
            accurate_integrator,
            looseness,
        } = other;
        self.ids = ids.clone();
        self.ball_kind = *ball_kind;
        self.gripper = gripper.clone();
        self.world = world.clone();
        self.drawn = drawn.clone();
        self.nominal = nominal.clone();
        self.layout = *layout;
        self.stepping = *stepping;
        self.rack_stepping = *rack_stepping;
        self.rack_is_tail = *rack_is_tail;
        self.contact_stepping = *contact_stepping;
        // Made for the values now copied, if it was made for other's own.
        let fresh = contact_reach.0 == other.sim.model_changes();
        self.contact_reach.0 = if fresh { self.sim.model_changes() } else { u64::MAX };
        self.contact_reach.1.clone_from(&contact_reach.1);
        self.accurate_integrator = *accurate_integrator;
        self.looseness = *looseness;
        Ok(())
    }

    /// Resets the world to the model's reference state, including the model
    /// fields an episode changes (the grasp weld off and as compiled, every
    /// ball free).
    pub fn reset(&mut self) -> Result<()> {
        self.nominal.restore_weld(&mut self.sim, self.ids.grasp)?;
        self.gripper.reset();
        self.looseness = Default::default();
        for ball in self.ids.balls {
            let (t, a) = BALL_FREE_MASK;
            self.sim.set_geom_collision(ball.geom, t, a)?;
        }
        self.sim.reset()
    }

    /// Holds ball `i` with the `grasp` weld at its current pose relative to
    /// the hand, and stops the hand's geoms from colliding with it.
    pub fn attach_ball(&mut self, i: usize) -> Result<()> {
        let ball = *self.ids.balls.get(i).ok_or(Error::IndexOutOfRange {
            kind: "ball",
            index: i,
            count: NUM_BALLS,
        })?;
        self.sim.weld_attach(self.ids.grasp, ball.body)?;
        let (t, a) = BALL_HELD_MASK;
        self.sim.set_geom_collision(ball.geom, t, a)?;
        Ok(())
    }

    /// The world's side of the "pseudo grip" (seed): when the hand closes,
    /// the ball whose centre lies within `tolerance` of the grip point, if
    /// any, is welded to the hand. Returns its index.
    pub fn grasp_ball_at_grip(&mut self, tolerance: f64) -> Result<Option<usize>> {
        self.sim.forward()?;
        let grip = self.sim.site_pose(self.ids.grip).translation.vector;
        let nearest = (0..NUM_BALLS)
            .map(|i| (i, (self.sim.body_position(self.ids.balls[i].body) - grip).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((i, d)) if d <= tolerance => {
                self.attach_ball(i)?;
                Ok(Some(i))
            }
            Some((i, d)) => {
                log::trace!(
                    "the closed fingers hold nothing: the nearest ball, {i}, is {:.1} mm from the grip",
                    1e3 * d
                );
                Ok(None)
            }
            None => Ok(None),
        }
    }

    /// The ball the grasp weld holds, if it is on.
    pub fn held_ball(&self) -> Option<usize> {
        let m = self.sim.model();
        if !m.equality_active(self.ids.grasp) {
            return None;
        }
        let (_, body2) = m.equality_objects(self.ids.grasp);
        self.ids.balls.iter().position(|b| b.body.index() == body2)
    }

    /// Switches the weld off and lets ball `i` collide with the hand again.
    pub fn release_ball(&mut self, i: usize) -> Result<()> {
        let ball = *self.ids.balls.get(i).ok_or(Error::IndexOutOfRange {
            kind: "ball",
            index: i,
            count: NUM_BALLS,
        })?;
        self.sim.weld_release(self.ids.grasp)?;
        let (t, a) = BALL_FREE_MASK;
        self.sim.set_geom_collision(ball.geom, t, a)?;
        self.looseness[i] = stepping::Looseness::LOOSE;
        Ok(())
    }

    /// The flight model of this scene's ball from the model's nominal
    /// constants (air, ball size, mass, inertia, fluid coefficients).
    pub fn flight_model(&self) -> crate::brain::ballistics::FlightModel {
        let m = self.sim.model();
        let b = self.ids.balls[0];
        let fluid = m.geom_fluid(b.geom);
        crate::brain::ballistics::FlightModel {
            gravity: nalgebra::Vector3::from(m.options().gravity),
            density: m.options().density,
            viscosity: m.options().viscosity,
            radius: m.geom_size(b.geom)[0],
            mass: m.body_mass(b.body),
            inertia: m.body_inertia(b.body)[0],
            blunt_drag: fluid[1],
            angular_drag: fluid[3],
        }
    }

    /// Ground truth: the ball's centre. For the world, scoring and tests only —
    /// never for the robot's brain.
    pub fn true_ball_position(&self, i: usize) -> nalgebra::Vector3<f64> {
        self.sim.body_position(self.ids.balls[i].body)
    }

    /// Sets the arm's joint angles to `q`, base to wrist 3 (world set-up).
    /// Derived quantities are left as they were: `sim.forward()` updates them.
    pub fn set_arm_pose(&mut self, q: &[f64; 6]) {
        for (j, &v) in self.ids.arm_joints.iter().zip(q) {
            let adr = self.sim.model().joint_qpos_adr(*j);
            self.sim.qpos_mut()[adr] = v;
        }
    }

    /// Places ball `i` at rest at `pos` (world set-up, before an episode).
    pub fn place_ball(&mut self, i: usize, pos: nalgebra::Vector3<f64>) -> Result<()> {
        let j = self.ids.balls[i].joint;
        let qa = self.sim.model().joint_qpos_adr(j);
        let da = self.sim.model().joint_dof_adr(j);
        let q = self.sim.qpos_mut();
        q[qa..qa + 3].copy_from_slice(pos.as_slice());
        q[qa + 3..qa + 7].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
        self.sim.qvel_mut()[da..da + 6].fill(0.0);
        // It may settle or fall: loose until seen still.
        self.looseness[i] = stepping::Looseness::LOOSE;
        self.sim.forward()
    }

    /// Ball `i`'s angular velocity in the world frame (a free joint's
    /// angular velocity is in the body's own frame).
    pub fn ball_spin(&self, i: usize) -> nalgebra::Vector3<f64> {
        self.sim.body_quat(self.ids.balls[i].body) * self.ball_local_spin(i)
    }

    /// Ball `i`'s centre, linear and angular velocity (world frame), read
    /// from its free joint: right after a step, where the derived `xpos`
    /// and `xquat` are still the step's start until the next `mj_forward`.
    pub fn ball_joint_state(&self, i: usize) -> [nalgebra::Vector3<f64>; 3] {
        let pa = self.sim.model().joint_qpos_adr(self.ids.balls[i].joint);
        let p = &self.sim.qpos()[pa..pa + 7];
        let quat =
            nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[3], p[4], p[5], p[6]));
        let v = self.ball_qvel(i);
        [
            nalgebra::Vector3::new(p[0], p[1], p[2]),
            nalgebra::Vector3::new(v[0], v[1], v[2]),
            quat * self.ball_local_spin(i),
        ]
    }

    /// Ball `i`'s free joint's velocities: linear (world frame), then
    /// angular (the ball's frame).
    fn ball_qvel(&self, i: usize) -> &[f64] {
        let da = self.sim.model().joint_dof_adr(self.ids.balls[i].joint);
        &self.sim.qvel()[da..da + 6]
    }

    /// Ball `i`'s angular velocity in its own frame.
    fn ball_local_spin(&self, i: usize) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::from_column_slice(&self.ball_qvel(i)[3..])
    }

    /// Whether the next step leaves the rack out: it is the model's fixed
    /// tail, its place is known, and every ball is clear of it.
    pub fn rack_left_out(&self) -> bool {
        let rack = match self.rack_stepping {
            stepping::RackStepping::LeftOutWhileClear if self.rack_is_tail => self.sim.fixed_tail_bounds(),
            _ => None,
        };
        let Some(rack) = rack else { return false };
        let (m, dt) = (self.sim.model(), self.sim.model().timestep());
        self.ids.balls.iter().enumerate().all(|(i, ball)| {
            let centre = self.sim.body_position(ball.body);
            let radius = m.geom_bounding_radius(ball.geom);
            stepping::clear_of(&rack, &centre, radius, self.ball_velocity(i).norm(), dt)
        })
    }

    /// Whether the next step may leave the collision test out: every ball
    /// apart from all it may touch ([`contacts::ContactReach::untouched`]),
    /// and clear of the rack where the rack is the model's tail.
    pub fn collisions_left_out(&self) -> bool {
        self.plan_collisions(self.rack_left_out(), &mut Vec::new())
    }

    /// The geoms the next step may leave out of the collision test, where
    /// it runs ([`contacts::ContactReach::untouched`]).
    pub fn geoms_left_out(&self) -> Vec<GeomId> {
        let mut out = Vec::new();
        if self.plan_collisions(self.rack_left_out(), &mut out) {
            out.clear();
        }
        out
    }

    /// What the next step leaves out of the collision test, the rack left
    /// out or not: whether the whole test (returned), else the geoms in
    /// `out`.
    fn plan_collisions(&self, rack_left_out: bool, out: &mut Vec<GeomId>) -> bool {
        out.clear();
        let stepping = self.contact_stepping == contacts::ContactStepping::LeftOutWhileApart;
        let Some(reach) = self.current_contact_reach().filter(|_| stepping) else {
            return false;
        };
        let speeds: [f64; NUM_BALLS] = std::array::from_fn(|i| self.ball_speed(i));
        let apart = reach.untouched(&self.sim, &speeds, out);
        apart && (rack_left_out || !self.rack_is_tail)
    }

    /// Whether ball `i` is apart from the arm and the hand within the next
    /// step ([`contacts::ContactReach::apart_from_arm`]); `None` where the
    /// scene cannot tell (its masks let other geoms touch, or its frames or
    /// values changed since its last step).
    pub fn ball_apart_from_arm(&self, i: usize) -> Option<bool> {
        let reach = self.current_contact_reach()?;
        Some(reach.apart_from_arm(&self.sim, i, self.ball_speed(i)))
    }

    /// The collision test's reach, if it holds for the model's values and
    /// the frames are the state's (or the last step's start's).
    fn current_contact_reach(&self) -> Option<&contacts::ContactReach> {
        let (made, reach) = &self.contact_reach;
        let current = *made == self.sim.model_changes() && self.sim.frames_current();
        reach.as_ref().filter(|_| current)
    }

    /// Whether any ball is loose ([`stepping::Looseness`]).
    pub fn any_ball_loose(&self) -> bool {
        self.any_loose_with(self.held_ball())
    }

    /// Whether any ball is loose while the hand holds `held`.
    fn any_loose_with(&self, held: Option<usize>) -> bool {
        (0..NUM_BALLS).any(|i| self.looseness[i].is_loose(held == Some(i)))
    }

    /// Ball `i`'s speed for the integrator choice (the spin's norm is the
    /// same in either frame).
    fn ball_speed(&self, i: usize) -> f64 {
        stepping::ball_speed(
            self.ball_velocity(i),
            self.ball_local_spin(i),
            self.ball_kind.radius(),
        )
    }

    /// Ball `i`'s linear velocity in the world frame.
    pub fn ball_velocity(&self, i: usize) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::from_column_slice(&self.ball_qvel(i)[..3])
    }

    /// Sets ball `i`'s angular velocity, given in the world frame (world
    /// set-up and tests; its pose must be current, as after
    /// [`Scene::place_ball`]): it is loose.
    pub fn set_ball_spin(&mut self, i: usize, w: nalgebra::Vector3<f64>) {
        self.looseness[i] = stepping::Looseness::LOOSE;
        let local = self.sim.body_quat(self.ids.balls[i].body).inverse() * w;
        let da = self.sim.model().joint_dof_adr(self.ids.balls[i].joint);
        self.sim.qvel_mut()[da + 3..da + 6].copy_from_slice(local.as_slice());
    }

    /// Sets ball `i`'s linear velocity (world set-up and tests): it is
    /// loose.
    pub fn set_ball_velocity(&mut self, i: usize, v: nalgebra::Vector3<f64>) {
        self.looseness[i] = stepping::Looseness::LOOSE;
        let da = self.sim.model().joint_dof_adr(self.ids.balls[i].joint);
        self.sim.qvel_mut()[da..da + 3].copy_from_slice(v.as_slice());
    }
}

/// The arm's and fingers' joint state, exactly as the simulation has it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    pub q: crate::io::Joints,
    pub qd: crate::io::Joints,
    pub fingers: [f64; 3],
}

impl Scene {
    /// The arm's and fingers' joint state (exact: noise is the world's to add).
    pub fn joints(&self) -> JointState {
        let m = self.sim.model();
        let (qpos, qvel) = (self.sim.qpos(), self.sim.qvel());
        let ids = &self.ids;
        JointState {
            q: std::array::from_fn(|i| qpos[m.joint_qpos_adr(ids.arm_joints[i])]),
            qd: std::array::from_fn(|i| qvel[m.joint_dof_adr(ids.arm_joints[i])]),
            fingers: std::array::from_fn(|i| qpos[m.joint_qpos_adr(ids.finger_joints[i])]),
        }
    }

    /// Everything the robot's sensors read, exactly (noise is the world's
    /// to add).
    pub fn observation(&self) -> crate::io::Observation {
        let s = self.joints();
        crate::io::Observation {
            time: self.sim.time(),
            q: s.q,
            qd: s.qd,
            fingers: s.fingers,
            torque: self.arm_torques(),
        }
    }

    /// The arm's actuator torques (N m).
    pub fn arm_torques(&self) -> crate::io::Joints {
        let force = self.sim.actuator_force();
        std::array::from_fn(|i| force[self.ids.arm_actuators[i].index()])
    }

    /// Writes a command into the actuators: arm velocity set-points beyond
    /// the servos' ctrlrange are an error (`Error::Limit`), finger set-points
    /// are clamped to their range.
    pub fn actuate(&mut self, command: &crate::io::Command) -> Result<()> {
        self.check_command(command)?;
        let m = self.sim.model();
        let finger_range: Vec<(f64, f64)> = (0..3)
            .map(|i| {
                m.actuator_ctrl_range(self.ids.finger_actuators[i])
                    .unwrap_or((f64::NEG_INFINITY, f64::INFINITY))
            })
            .collect();
        let ids = self.ids.clone();
        let ctrl = self.sim.ctrl_mut();
        for i in 0..6 {
            ctrl[ids.arm_actuators[i].index()] = command.arm_velocity[i];
        }
        for (i, (lo, hi)) in finger_range.into_iter().enumerate() {
            ctrl[ids.finger_actuators[i].index()] = command.fingers[i].clamp(lo, hi);
        }
        Ok(())
    }

    /// Whether the servos accept `command`: an arm velocity beyond a
    /// servo's ctrlrange (or NaN) is `Error::Limit`.
    pub fn check_command(&self, command: &crate::io::Command) -> Result<()> {
        let m = self.sim.model();
        for (i, &v) in command.arm_velocity.iter().enumerate() {
            let a = self.ids.arm_actuators[i];
            let limit = m.actuator_ctrl_range(a).map_or(f64::INFINITY, |r| r.1);
            // A relative 1e-9 for set-points computed at exactly the limit.
            if v.is_nan() || v.abs() / (1.0 + 1e-9) > limit {
                return Err(Error::Limit {
                    joint: i + 1,
                    kind: crate::error::LimitKind::Speed,
                    value: v,
                    limit,
                });
            }
        }
        Ok(())
    }

    /// One physics step under `command`, then the gripper's mechanics (the
    /// weld made or broken from what the fingers do).
    pub fn step_under(&mut self, command: &crate::io::Command) -> Result<()> {
        self.actuate(command)?;
        // A step does not make or break the weld (the gripper does, below).
        let held = self.held_ball();
        let in_play = held.is_some() || self.any_loose_with(held);
        let integrator = stepping::integrator(self.stepping, self.accurate_integrator, in_play);
        self.sim.set_integrator(integrator);
        if self.contact_reach.0 != self.sim.model_changes() {
            let reach = contact_reach(self.sim.model(), &self.ids, self.rack_is_tail);
            self.contact_reach = (self.sim.model_changes(), reach);
        }
        let fixed_tail = self.rack_left_out();
        let mut untouched = std::mem::take(&mut self.untouched);
        let collisions = self.plan_collisions(fixed_tail, &mut untouched);
        let stepped = self.sim.step_leaving_out(crate::mujoco::LeftOut {
            fixed_tail,
            collisions,
            geoms: &untouched,
        });
        self.untouched = untouched;
        stepped?;
        for i in 0..NUM_BALLS {
            let speed = self.ball_speed(i);
            self.looseness[i].update(held == Some(i), speed);
        }
        let fingers = self.joints().fingers;
        gripper::Gripper::after_step(self, &command.fingers, &fingers)
    }
}
