//! What the robot's brain knows before it looks: its own model files (a
//! nominal copy of itself and of the table — never the world's files), the
//! rack it was told about (the rules' nominal layout, [`crate::layout`]) and
//! nominal physical constants, each with its source.
//!
//! The world may differ from all of this (a moved cup, another drag); the
//! brain learns such differences only through its sensors.

use crate::brain::ballistics::FlightModel;
use crate::brain::capture::RimContact;
use crate::brain::kinematics::{self, Joints};
use crate::brain::limits::Limits;
use crate::error::Result;
use crate::layout::{CupSpec, Layout, Table};
use crate::mujoco::Model;
use crate::plant::equipment::{self, Side};
use crate::plant::mjcf::MjcfSource;
use crate::plant::{BallKind, Scene};
use nalgebra::Vector3;
use std::sync::{Mutex, PoisonError};

/// Where the arm waits while the camera looks: out of the overhead
/// camera's view of the balls, and near the poses that reach them. The
/// upper arm leans back 42° over the base, the elbow is bent 1.5 rad and
/// the hand points down (the palm hides the marker between the fingers
/// from the camera), all behind the table's near edge as the camera sees
/// it. The reaches that start here, to 10 cm over a ball anywhere on the
/// placement region at 90 % of the limits, take 0.57 s on average and 0.78
/// s at most (the base's turn to the side); from the upright
/// [`READY_POSE`] they took 0.94 and 1.08 s (the elbow's 1.7–2.5 rad).
pub const PARK_POSE: Joints = [
    0.0,
    -2.3,
    1.5,
    0.8,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_2,
];

/// Where the arm is left standing when a program starts
/// ([`crate::plant::READY_POSE`], the operator's manual; the world starts
/// its episodes there). It is out of the overhead camera's view of the
/// balls, as the parking pose is (`tests/vision.rs` checks both).
pub const READY_POSE: Joints = crate::plant::READY_POSE;

/// Whether the arm at `q` (as the encoders read it) stands where it is
/// known to hide no ball from the camera: within 0.01 rad of the parking or
/// the ready pose at every joint (the encoders scatter by 1e-4 rad).
pub fn out_of_view(q: &Joints) -> bool {
    [PARK_POSE, READY_POSE]
        .iter()
        .any(|pose| pose.iter().zip(q).all(|(a, b)| (a - b).abs() <= 0.01))
}

/// Everything the brain knows before it looks, loaded once from its own files.
#[derive(Debug, Clone)]
pub struct Knowledge {
    pub ball: BallKind,
    /// The arm's limits, from its own model.
    pub limits: Limits,
    /// The table and rack it was told about.
    pub layout: Layout,
    /// Rim centres of the rack it was told about (0 = apex); empty for a
    /// random rack, whose cups it must find.
    pub rack: Vec<Vector3<f64>>,
    /// The cups' nominal dimensions.
    pub cup: CupSpec,
    /// Height of the table top (m), from its own model.
    pub table_top_z: f64,
    /// Nominal flight constants of the ball.
    pub flight: FlightModel,
    /// The calibration marker on the hand: its radius and its centre in the
    /// ee frame (its own model: the marker sits on the grip point).
    pub marker_radius: f64,
    pub marker_in_ee: Vector3<f64>,
}

impl Knowledge {
    /// For the stock layout (the seed's table and rack).
    pub fn load(ball: BallKind) -> Result<Knowledge> {
        Knowledge::for_layout(ball, Layout::default())
    }

    /// For a table and the rack it was told about.
    pub fn for_layout(ball: BallKind, layout: Layout) -> Result<Knowledge> {
        let model = load_model(ball, layout.table)?;
        let m = model.sim.model();
        let limits = Limits::from_model(m, &model.ids)?;
        let cup = layout.table.cup();
        let rack = layout
            .told_rack()
            .unwrap_or_default()
            .iter()
            .map(|[x, y]| Vector3::new(*x, *y, cup.height))
            .collect();
        let top = model.ids.table_top;
        let table_top_z = model.sim.geom_pose(top).translation.vector.z + m.geom_size(top)[2];
        let marker = m.geom("marker")?;
        let marker_in_ee = kinematics::grip_in_ee();
        Ok(Knowledge {
            ball,
            limits,
            layout,
            rack,
            cup,
            table_top_z,
            flight: flight_model(ball),
            marker_radius: m.geom_size(marker)[0],
            marker_in_ee,
        })
    }
}

/// Loads the brain's own model (for planning rollouts): its nominal robot,
/// the ball's nominal spec and the table (`brain_seed.xml`,
/// `brain_pingpong.xml` for the seed's table; assembled by
/// [`equipment::root_xml`] for another).
pub fn load_model(ball: BallKind, table: Table) -> Result<Scene> {
    let layout = Layout {
        table,
        ..Layout::default()
    };
    let model = match MjcfSource::current() {
        MjcfSource::Embedded => compiled_once(ball, layout)?,
        // A tree on disk is read each time: edits to it are seen.
        source => equipment::load(&source, ball, layout, Side::Brain)?,
    };
    Scene::from_model(model, ball)
}

/// The brain's models of the MJCF built into the binary, compiled once a
/// process: an episode loads its own model three times (its knowledge, its
/// planner's twin and its latency test's twin), and a sweep every episode.
static COMPILED: Mutex<Vec<((BallKind, Table), Model)>> = Mutex::new(Vec::new());

/// A copy (`mj_copyModel`: the same values, bit for bit) of the brain's
/// model of the built-in MJCF for `ball` on `layout`'s table, compiled the
/// first time it is asked for.
fn compiled_once(ball: BallKind, layout: Layout) -> Result<Model> {
    let key = (ball, layout.table);
    let mut compiled = COMPILED.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((_, model)) = compiled.iter().find(|(k, _)| *k == key) {
        return model.try_clone();
    }
    let model = equipment::load(&MjcfSource::Embedded, ball, layout, Side::Brain)?;
    let copy = model.try_clone()?;
    compiled.push((key, model));
    Ok(copy)
}

/// Rim centres of the stock rack the robot is told about (0 = apex).
pub fn nominal_rack(ball: BallKind) -> Result<Vec<Vector3<f64>>> {
    Ok(Knowledge::load(ball)?.rack)
}

/// Nominal flight constants of a ball, as the robot knows them.
///
/// - Air: ISO 2533 standard atmosphere at sea level, 15 °C: 1.225 kg/m³
///   rounded to 1.2, dynamic viscosity 1.8e-5 Pa s; g = 9.81 m/s².
/// - Ping-pong ball: ITTF Technical Leaflet T3, 40 mm, 2.7 g; a thin shell,
///   so I = 2/3 m r².
/// - Seed ball: the seed report's 0.05 m, 0.06545 kg solid sphere, I = 2/5 m r².
/// - Drag: MuJoCo's ellipsoid model with the blunt coefficient 0.225 (a
///   sphere's C_d ≈ 0.45 at these Reynolds numbers, Achenbach 1972, is
///   C_blunt π r² |v| v = C_d/2 ρ A |v| v) and the angular coefficient 1.5.
pub fn flight_model(ball: BallKind) -> FlightModel {
    let (radius, mass, shape) = match ball {
        BallKind::Seed => (0.025, 0.06545, 2.0 / 5.0),
        BallKind::Pingpong => (0.020, 0.0027, 2.0 / 3.0),
    };
    FlightModel {
        gravity: Vector3::new(0.0, 0.0, -9.81),
        density: 1.2,
        viscosity: 1.8e-5,
        radius,
        mass,
        inertia: shape * mass * radius * radius,
        blunt_drag: 0.225,
        angular_drag: 1.5,
    }
}

/// What a ball does on a cup's rim, from its contact values in the
/// robot's own model files (`mjcf/contacts_*.xml`): the seed ball keeps no
/// bounce (the seed's Bullet scene, restitution 0; its normal e on the
/// table and cups is 0–0.14), the ping-pong ball bounces off a cup at
/// e ≈ 0.6.
pub fn rim_contact(ball: BallKind) -> RimContact {
    match ball {
        BallKind::Seed => RimContact::Dead,
        BallKind::Pingpong => RimContact::Bounces,
    }
}
