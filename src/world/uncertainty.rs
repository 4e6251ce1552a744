//! The world's seeded uncertainty: per episode, the world's physical
//! parameters are drawn from the seed out of the ranges in a TOML file
//! (`mjcf/realistic.toml` ships, each range commented with its source) and
//! written into the world's model. The brain knows the nominal values only.
//!
//! Same seed + same file = the same draw, bit for bit (ChaCha8 on a stream
//! of its own, apart from the ball placement's).

use crate::error::{Error, Result};
use crate::mujoco::{ActuatorId, BodyId, CameraId, GeomId, Model, SiteId};
use crate::plant::mjcf::MjcfSource;
use crate::plant::{BallKind, Scene, SceneIds};
use crate::world::sensor_noise::EncoderNoise;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// ChaCha8 stream of the world's draws: the ball placement uses stream 0
/// of the same seed, so the two never share numbers.
const DRAW_STREAM: u64 = 0x0077_001d;

/// A closed range `[lo, hi]` drawn uniformly.
pub type Range = [f64; 2];

/// One ball's ranges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallRanges {
    pub mass_kg: Range,
    pub diameter_m: Range,
    /// C_d of the sphere; MuJoCo's blunt coefficient is C_d / 2.
    pub drag_coefficient: Range,
    /// Normal coefficient of restitution of the ball on the table top, the
    /// contact's own (without air): mapped onto the damping of the table's
    /// solref (see [`damping_ratio`]). `0 <= lo <= hi <= 1`.
    pub table_restitution: Range,
    /// The same against the cups' walls and bottoms.
    pub cup_restitution: Range,
}

/// The ranges of everything the world draws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    pub pingpong: BallRanges,
    pub seed: BallRanges,
    /// Air density as a factor of the nominal 1.2 kg/m³.
    pub air_density_scale: Range,
    /// Each cup lies uniformly within this distance (m) of its rack spot.
    pub cup_jitter_m: f64,
    /// Each arm servo's velocity gain as a factor of its nominal kv.
    pub servo_gain_scale: Range,
    /// From the robot's command to the actuators acting on it, s (whole
    /// control ticks once applied). Within 0–50 ms.
    pub command_latency_s: Range,
    /// Added to the gripper's nominal release latency per episode (the
    /// robot knows only the nominal), s. Within ±0.1 s.
    pub release_jitter_s: Range,
    /// The overhead camera's mount lies uniformly within this distance (m)
    /// of its nominal position. Below 0.05 m.
    pub camera_position_error_m: f64,
    /// ... and is turned about a uniformly random axis by up to this angle
    /// (degrees). Below 5°.
    pub camera_angle_error_deg: f64,
    /// The camera's white noise per channel and pixel, grey levels (0–255
    /// scale). `0 <= lo <= hi <= 50`.
    pub image_noise_sigma: Range,
    /// The image's brightness as a factor of the nominal scene's.
    pub image_brightness: Range,
    /// The encoders' white noise (fixed for the arm, not drawn).
    pub encoder: EncoderNoise,
}

/// Which world an episode runs in.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum WorldSpec {
    /// The stock model as loaded: nothing drawn.
    #[default]
    Nominal,
    /// Parameters drawn per episode from these ranges.
    Drawn(Box<WorldConfig>),
    /// Drawn as [`WorldSpec::Drawn`], then every source but one put back to
    /// its stock value (`beerpong sensitivity`).
    Isolated(Box<WorldConfig>, Source),
}

/// The world's sources of uncertainty, each a group of [`WorldDraw`] fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The ball's mass and diameter.
    BallSize,
    /// The ball's drag coefficient.
    Drag,
    /// The ball's restitution on the table and the cups.
    Restitution,
    /// The air's density.
    Air,
    /// Each cup's place around its rack spot.
    Cups,
    /// The arm servos' velocity gains.
    Servos,
    /// The joint and finger encoders' noise.
    Encoders,
    /// The command latency.
    Latency,
    /// The gripper's release jitter.
    ReleaseJitter,
    /// The overhead camera's mount.
    CameraMount,
    /// The image's noise and brightness.
    Image,
}

impl Source {
    pub const ALL: [Source; 11] = [
        Source::BallSize,
        Source::Drag,
        Source::Restitution,
        Source::Air,
        Source::Cups,
        Source::Servos,
        Source::Encoders,
        Source::Latency,
        Source::ReleaseJitter,
        Source::CameraMount,
        Source::Image,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Source::BallSize => "ball size and mass",
            Source::Drag => "drag",
            Source::Restitution => "restitution",
            Source::Air => "air density",
            Source::Cups => "cup placement",
            Source::Servos => "servo gains",
            Source::Encoders => "encoder noise",
            Source::Latency => "command latency",
            Source::ReleaseJitter => "release jitter",
            Source::CameraMount => "camera mount",
            Source::Image => "image noise and brightness",
        }
    }
}

impl WorldSpec {
    /// `nominal`, `realistic` (the scene tree's `realistic.toml`) or a
    /// TOML file's path.
    pub fn parse(s: &str) -> Result<WorldSpec> {
        match s {
            "nominal" => Ok(WorldSpec::Nominal),
            "realistic" => {
                let (source, name) = (MjcfSource::current(), "realistic.toml");
                let bytes = source.read(name)?;
                let text = String::from_utf8_lossy(&bytes);
                WorldConfig::from_text(&text, &source.label(name)).map(Self::drawn)
            }
            path => WorldConfig::from_file(Path::new(path)).map(Self::drawn),
        }
    }

    fn drawn(config: WorldConfig) -> WorldSpec {
        WorldSpec::Drawn(Box::new(config))
    }
}

impl WorldConfig {
    /// Reads and checks a world file.
    pub fn from_file(path: &Path) -> Result<WorldConfig> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        WorldConfig::from_text(&text, path)
    }

    /// Parses and checks a world file's text; `path` names it in errors.
    pub fn from_text(text: &str, path: &Path) -> Result<WorldConfig> {
        let config: WorldConfig = toml::from_str(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            line: e.span().map_or(0, |s| text[..s.start].lines().count().max(1)),
            message: e.message().to_owned(),
        })?;
        config.check().map_err(|message| Error::Parse {
            path: path.to_path_buf(),
            line: 0,
            message,
        })?;
        Ok(config)
    }

    fn check(&self) -> std::result::Result<(), String> {
        let within = |name: &str, r: Range, min: f64, max: f64| {
            if r.iter().all(|v| v.is_finite() && (min..=max).contains(v)) && r[0] <= r[1] {
                Ok(())
            } else if r[0] == r[1] {
                Err(format!("{name} = {}: need {min} <= value <= {max}", r[0]))
            } else {
                Err(format!("{name} = {r:?}: need {min} <= lo <= hi <= {max}"))
            }
        };
        let positive = |name: &str, r: Range| {
            if r.iter().all(|v| v.is_finite() && *v > 0.0) && r[0] <= r[1] {
                Ok(())
            } else {
                Err(format!("{name} = {r:?}: need 0 < lo <= hi"))
            }
        };
        for (kind, b) in [("pingpong", &self.pingpong), ("seed", &self.seed)] {
            positive(&format!("{kind}.mass_kg"), b.mass_kg)?;
            positive(&format!("{kind}.diameter_m"), b.diameter_m)?;
            positive(&format!("{kind}.drag_coefficient"), b.drag_coefficient)?;
            within(
                &format!("{kind}.table_restitution"),
                b.table_restitution,
                0.0,
                1.0,
            )?;
            within(&format!("{kind}.cup_restitution"), b.cup_restitution, 0.0, 1.0)?;
        }
        positive("air_density_scale", self.air_density_scale)?;
        positive("servo_gain_scale", self.servo_gain_scale)?;
        positive("image_brightness", self.image_brightness)?;
        within("command_latency_s", self.command_latency_s, 0.0, 0.05)?;
        within("release_jitter_s", self.release_jitter_s, -0.1, 0.1)?;
        within("image_noise_sigma", self.image_noise_sigma, 0.0, 50.0)?;
        within(
            "camera_position_error_m",
            [self.camera_position_error_m; 2],
            0.0,
            0.05,
        )?;
        within(
            "camera_angle_error_deg",
            [self.camera_angle_error_deg; 2],
            0.0,
            5.0,
        )?;
        self.encoder.check()?;
        if !(self.cup_jitter_m.is_finite() && (0.0..0.04).contains(&self.cup_jitter_m)) {
            return Err(format!(
                "cup_jitter_m = {}: need 0 <= jitter < 0.04",
                self.cup_jitter_m
            ));
        }
        Ok(())
    }

    /// The draw for episode `seed` in a scene of `cups` cups.
    pub fn draw(&self, seed: u64, ball: BallKind, cups: usize) -> WorldDraw {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(DRAW_STREAM);
        let mut u = |r: Range| r[0] + (r[1] - r[0]) * rng.random::<f64>();
        let b = match ball {
            BallKind::Seed => &self.seed,
            BallKind::Pingpong => &self.pingpong,
        };
        let (mass_kg, diameter_m, drag_coefficient) = (u(b.mass_kg), u(b.diameter_m), u(b.drag_coefficient));
        let air_density_scale = u(self.air_density_scale);
        let servo_gain_scale = std::array::from_fn(|_| u(self.servo_gain_scale));
        let cup_offsets_m = (0..cups)
            .map(|_| {
                let (a, b) = (u([0.0, 1.0]), u([0.0, 1.0]));
                disc_point(self.cup_jitter_m, a, b)
            })
            .collect();
        // Drawn after the first draws, which keep their numbers.
        let (table_restitution, cup_restitution) = (u(b.table_restitution), u(b.cup_restitution));
        let command_latency_s = u(self.command_latency_s);
        let release_jitter_s = u(self.release_jitter_s);
        let camera_offset_m = {
            // Uniform in the ball: rejection from the cube around it.
            let p = loop {
                let p = [0; 3].map(|_| u([-1.0, 1.0]));
                if p.iter().map(|x| x * x).sum::<f64>() <= 1.0 {
                    break p;
                }
            };
            p.map(|x| x * self.camera_position_error_m)
        };
        let camera_rotation_rad = {
            // A uniform axis (z and azimuth uniform), an angle uniform in
            // [0, max].
            let (z, a) = (u([-1.0, 1.0]), u([0.0, std::f64::consts::TAU]));
            let angle = u([0.0, self.camera_angle_error_deg.to_radians()]);
            let rho = (1.0 - z * z).max(0.0).sqrt();
            [rho * a.cos(), rho * a.sin(), z].map(|c| c * angle)
        };
        let image_noise_sigma = u(self.image_noise_sigma);
        let image_brightness = u(self.image_brightness);
        WorldDraw {
            ball_mass_kg: mass_kg,
            ball_diameter_m: diameter_m,
            drag_coefficient,
            air_density_scale,
            cup_offsets_m,
            servo_gain_scale,
            table_restitution,
            cup_restitution,
            command_latency_s,
            release_jitter_s,
            camera_offset_m,
            camera_rotation_rad,
            image_noise_sigma,
            image_brightness,
            encoder: self.encoder,
        }
    }
}

/// A point uniform over the disc of `radius` about the origin from two
/// uniform numbers in [0, 1): radius ∝ √a, angle 2π b.
fn disc_point(radius: f64, a: f64, b: f64) -> [f64; 2] {
    let (r, angle) = (radius * a.sqrt(), std::f64::consts::TAU * b);
    [r * angle.cos(), r * angle.sin()]
}

/// ChaCha8 stream of the re-racks' cup jitter.
const RERACK_STREAM: u64 = 0x0077_00c5;

/// The cup jitter of re-rack `index` of episode `seed` for `cups` cups
/// (x, y per cup, m): each cup uniformly within `cup_jitter_m` of its
/// formation spot, as the draw places a rack's cups; none in the nominal
/// world, or where the cups' placement is not the source isolated.
pub fn rerack_jitter(spec: &WorldSpec, seed: u64, index: u64, cups: usize) -> Vec<[f64; 2]> {
    let radius = match spec {
        WorldSpec::Drawn(c) => c.cup_jitter_m,
        WorldSpec::Isolated(c, Source::Cups) => c.cup_jitter_m,
        WorldSpec::Nominal | WorldSpec::Isolated(..) => 0.0,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    rng.set_stream(RERACK_STREAM);
    (0..cups)
        .map(|_| {
            let (a, b) = (rng.random::<f64>(), rng.random::<f64>());
            disc_point(radius, a, b)
        })
        .collect()
}

/// The damping ratio ζ of a linear spring-damper contact whose coefficient
/// of restitution is `e`: e = exp(−π ζ / √(1 − ζ²)), so ζ = −ln e /
/// √(π² + ln² e); e = 0 gives ζ = 1 (critical damping), e = 1 gives 0.
pub fn damping_ratio(e: f64) -> f64 {
    if e <= 0.0 {
        return 1.0;
    }
    let l = e.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

/// The coefficient of restitution of a linear contact of damping ratio ζ
/// (the inverse of [`damping_ratio`]; 0 from ζ = 1 on).
pub fn restitution(zeta: f64) -> f64 {
    if zeta >= 1.0 {
        return 0.0;
    }
    (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
}

/// The restitution a contact's solref stands for: direct form
/// `(-k, -b)`: ζ = b / (2 √k); standard form `(timeconst, dampratio)`: ζ =
/// dampratio (the impedance's scaling of it left out).
fn solref_restitution(solref: [f64; 2]) -> f64 {
    if solref[0] < 0.0 {
        restitution(-solref[1] / (2.0 * (-solref[0]).sqrt()))
    } else {
        restitution(solref[1])
    }
}

/// `solref` with its damping set for restitution `e`, stiffness (or time
/// constant) kept. The stock restitution gives the stock solref exactly.
fn solref_for(solref: [f64; 2], e: f64) -> [f64; 2] {
    if e == solref_restitution(solref) {
        solref
    } else if solref[0] < 0.0 {
        [solref[0], -2.0 * damping_ratio(e) * (-solref[0]).sqrt()]
    } else {
        [solref[0], damping_ratio(e)]
    }
}

/// The values drawn for one episode (reported in its JSON as `"world"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldDraw {
    pub ball_mass_kg: f64,
    pub ball_diameter_m: f64,
    pub drag_coefficient: f64,
    pub air_density_scale: f64,
    /// Each cup's shift from its rack spot (x, y), m.
    pub cup_offsets_m: Vec<[f64; 2]>,
    pub servo_gain_scale: [f64; 6],
    /// The ball's coefficient of restitution on the table (the contact's).
    pub table_restitution: f64,
    /// ... and on the cups.
    pub cup_restitution: f64,
    /// From a command to the actuators acting on it, s.
    pub command_latency_s: f64,
    /// Added to the gripper's nominal release latency, s.
    pub release_jitter_s: f64,
    /// The overhead camera's position error in its body's frame, m.
    pub camera_offset_m: [f64; 3],
    /// The camera's orientation error: a rotation vector (axis × angle,
    /// rad) in its body's frame, applied before the nominal orientation.
    pub camera_rotation_rad: [f64; 3],
    /// The image's white noise, grey levels per channel.
    pub image_noise_sigma: f64,
    /// The image's brightness factor.
    pub image_brightness: f64,
    /// The encoders' noise.
    pub encoder: EncoderNoise,
}

impl WorldDraw {
    /// The stock values of `stock` with only `source`'s fields from `self`.
    pub fn isolate(&self, source: Source, stock: &WorldDraw) -> WorldDraw {
        let mut d = stock.clone();
        match source {
            Source::BallSize => {
                (d.ball_mass_kg, d.ball_diameter_m) = (self.ball_mass_kg, self.ball_diameter_m)
            }
            Source::Drag => d.drag_coefficient = self.drag_coefficient,
            Source::Restitution => {
                (d.table_restitution, d.cup_restitution) = (self.table_restitution, self.cup_restitution)
            }
            Source::Air => d.air_density_scale = self.air_density_scale,
            Source::Cups => d.cup_offsets_m = self.cup_offsets_m.clone(),
            Source::Servos => d.servo_gain_scale = self.servo_gain_scale,
            Source::Encoders => d.encoder = self.encoder,
            Source::Latency => d.command_latency_s = self.command_latency_s,
            Source::ReleaseJitter => d.release_jitter_s = self.release_jitter_s,
            Source::CameraMount => {
                (d.camera_offset_m, d.camera_rotation_rad) = (self.camera_offset_m, self.camera_rotation_rad)
            }
            Source::Image => {
                (d.image_noise_sigma, d.image_brightness) = (self.image_noise_sigma, self.image_brightness)
            }
        }
        d
    }

    /// The overhead camera's mount this draw gives a camera mounted at
    /// `pos`, `quat` (w, x, y, z): position plus the offset, orientation
    /// turned by the rotation vector in the parent frame. The zero error
    /// gives the mount exactly.
    pub fn camera_mount(&self, pos: [f64; 3], quat: [f64; 4]) -> ([f64; 3], [f64; 4]) {
        if self.camera_offset_m == [0.0; 3] && self.camera_rotation_rad == [0.0; 3] {
            return (pos, quat);
        }
        let p = std::array::from_fn(|i| pos[i] + self.camera_offset_m[i]);
        let q0 = UnitQuaternion::new_normalize(Quaternion::new(quat[0], quat[1], quat[2], quat[3]));
        let q = UnitQuaternion::from_scaled_axis(Vector3::from(self.camera_rotation_rad)) * q0;
        (p, [q.w, q.i, q.j, q.k])
    }
}

/// The stock values the draws replace, captured when the world is loaded,
/// so that every draw starts from them (draws never accumulate).
#[derive(Debug, Clone, PartialEq)]
pub struct Nominal {
    /// Per ball: body, geom, mass, inertia, radius, blunt drag.
    balls: Vec<(BodyId, GeomId, f64, [f64; 3], f64, f64)>,
    density: f64,
    cup_geoms: Vec<(usize, GeomId, [f64; 3])>,
    cup_sites: Vec<(usize, SiteId, [f64; 3])>,
    servos: Vec<(ActuatorId, f64)>,
    /// The table top and its solref.
    table: (GeomId, [f64; 2]),
    /// The cups' walls and bottoms (not the liquid) and their solrefs.
    cup_surfaces: Vec<(GeomId, [f64; 2])>,
    /// The overhead camera and its mount (position, quaternion).
    camera: (CameraId, [f64; 3], [f64; 4]),
    /// The grasp weld's second body and `eq_data` as compiled, which
    /// every grasp overwrites ([`Nominal::restore_weld`]).
    grasp: (BodyId, Vec<f64>),
}

impl Nominal {
    pub fn of(m: &Model, ids: &SceneIds) -> Nominal {
        let cup_of = |name: Option<&str>| {
            name.and_then(|n| n.strip_prefix("cup"))
                .and_then(|n| n.split_once('_'))
                .and_then(|(k, _)| k.parse::<usize>().ok())
                .filter(|k| *k < ids.cups.len())
        };
        Nominal {
            balls: ids
                .balls
                .iter()
                .map(|b| {
                    let (radius, fluid) = (m.geom_size(b.geom)[0], m.geom_fluid(b.geom)[1]);
                    (
                        b.body,
                        b.geom,
                        m.body_mass(b.body),
                        m.body_inertia(b.body),
                        radius,
                        fluid,
                    )
                })
                .collect(),
            density: m.options().density,
            cup_geoms: m
                .geoms()
                .filter_map(|g| cup_of(m.name(g)).map(|k| (k, g, m.geom_offset(g))))
                .collect(),
            cup_sites: ids
                .cups
                .iter()
                .enumerate()
                .flat_map(|(k, c)| [(k, c.base), (k, c.rim)])
                .map(|(k, s)| (k, s, m.site_offset(s)))
                .collect(),
            servos: ids
                .arm_actuators
                .iter()
                .map(|&a| (a, m.actuator_gain(a)))
                .collect(),
            table: (ids.table_top, m.geom_solref(ids.table_top)),
            cup_surfaces: m
                .geoms()
                .filter(|&g| {
                    cup_of(m.name(g)).is_some() && !m.name(g).is_some_and(|n| n.ends_with("_liquid"))
                })
                .map(|g| (g, m.geom_solref(g)))
                .collect(),
            camera: {
                let (pos, quat) = m.camera_mount(ids.overhead);
                (ids.overhead, pos, quat)
            },
            grasp: {
                let (_, body2) = m.equality_objects(ids.grasp);
                let body = m
                    .bodies()
                    .find(|b| b.index() == body2)
                    .unwrap_or(ids.balls[0].body);
                (body, m.equality_data(ids.grasp).to_vec())
            },
        }
    }

    /// The grasp weld switched off and as compiled: the body and relative
    /// pose of the last grasp would otherwise stay in the model, and a used
    /// world's model differ from a fresh one's.
    pub fn restore_weld(
        &self,
        sim: &mut crate::mujoco::Simulation,
        eq: crate::mujoco::EqualityId,
    ) -> Result<()> {
        sim.weld_restore(eq, self.grasp.0, &self.grasp.1)
    }
}

/// Writes a draw into the world's model, from the nominal values.
pub fn apply(scene: &mut Scene, draw: &WorldDraw) -> Result<()> {
    let n = scene.nominal.clone();
    let radius = draw.ball_diameter_m / 2.0;
    let mut opt = scene.sim.options();
    opt.density = n.density * draw.air_density_scale;
    scene.sim.set_options(&opt)?;
    move_cups(scene, &draw.cup_offsets_m)?;
    let mut values = scene.sim.model_values();
    for &(body, geom, mass, inertia, r0, _) in &n.balls {
        // Same shape (shell or solid): I scales with m r².
        let scale = draw.ball_mass_kg / mass * (radius / r0).powi(2);
        values.set_body_inertial(body, draw.ball_mass_kg, inertia.map(|i| i * scale))?;
        values.set_sphere_radius(geom, radius)?;
        values.set_blunt_drag(geom, draw.drag_coefficient / 2.0)?;
    }
    for (i, &(a, kv)) in n.servos.iter().enumerate() {
        values.set_velocity_gain(a, kv * draw.servo_gain_scale[i])?;
    }
    let (table, solref) = n.table;
    values.set_geom_solref(table, solref_for(solref, draw.table_restitution))?;
    for &(g, solref) in &n.cup_surfaces {
        values.set_geom_solref(g, solref_for(solref, draw.cup_restitution))?;
    }
    let (camera, pos, quat) = n.camera;
    let (pos, quat) = draw.camera_mount(pos, quat);
    values.set_camera_mount(camera, pos, quat)?;
    scene.gripper.release_jitter = draw.release_jitter_s;
    scene.sim.set_constants()
}

/// Moves every cup (its walls, bottom, liquid and sites) by `offsets[k]`
/// (x, y) from its place in the model; a cup without an offset goes back.
pub fn move_cups(scene: &mut Scene, offsets: &[[f64; 2]]) -> Result<()> {
    set_cups(scene, |_| true, |k| offsets.get(k).copied().unwrap_or([0.0; 2]))
}

/// Puts the geoms and sites of the cups that `which` admits at their places
/// in the model moved by `shift(k)` (x, y).
fn set_cups(
    scene: &mut Scene,
    which: impl Fn(usize) -> bool,
    shift: impl Fn(usize) -> [f64; 2],
) -> Result<()> {
    let n = scene.nominal.clone();
    let mut values = scene.sim.model_values();
    for &(k, g, p) in n.cup_geoms.iter().filter(|g| which(g.0)) {
        let d = shift(k);
        values.set_geom_offset(g, [p[0] + d[0], p[1] + d[1], p[2]])?;
    }
    for &(k, s, p) in n.cup_sites.iter().filter(|s| which(s.0)) {
        let d = shift(k);
        values.set_site_offset(s, [p[0] + d[0], p[1] + d[1], p[2]])?;
    }
    Ok(())
}

/// Stands cup `k` (every geom and site of it) on the table with its rim
/// centre at `rim` (x, y): moved from its place in the model by the
/// difference, at the model's height (a cup taken away comes back).
pub fn place_cup(scene: &mut Scene, k: usize, rim: [f64; 2]) -> Result<()> {
    let rim_site = scene.ids.cups.get(k).map(|c| c.rim);
    let Some(&(_, _, p)) = scene.nominal.cup_sites.iter().find(|s| Some(s.1) == rim_site) else {
        return Err(Error::IndexOutOfRange {
            kind: "cup",
            index: k,
            count: scene.ids.cups.len(),
        });
    };
    let d = [rim[0] - p[0], rim[1] - p[1]];
    set_cups(scene, |j| j == k, |_| d)
}

/// Moves cup `k` (every geom and site of it) `dz` (m) down from where it
/// stands.
pub fn lower_cup(scene: &mut Scene, k: usize, dz: f64) -> Result<()> {
    let n = scene.nominal.clone();
    for &(_, g, _) in n.cup_geoms.iter().filter(|g| g.0 == k) {
        let p = scene.sim.model().geom_offset(g);
        scene
            .sim
            .model_values()
            .set_geom_offset(g, [p[0], p[1], p[2] + dz])?;
    }
    for &(_, s, _) in n.cup_sites.iter().filter(|s| s.0 == k) {
        let p = scene.sim.model().site_offset(s);
        scene
            .sim
            .model_values()
            .set_site_offset(s, [p[0], p[1], p[2] + dz])?;
    }
    Ok(())
}

/// The draw of the stock values: every factor in [`apply`] exactly 1, no
/// error, no noise. Applying it gives the stock world bit for bit.
pub fn stock_draw(scene: &Scene) -> Result<WorldDraw> {
    let n = &scene.nominal;
    let &(_, _, mass, _, radius, blunt) = n.balls.first().ok_or(Error::ModelMismatch {
        what: "no ball to restore".into(),
    })?;
    Ok(WorldDraw {
        ball_mass_kg: mass,
        ball_diameter_m: 2.0 * radius,
        drag_coefficient: 2.0 * blunt,
        air_density_scale: 1.0,
        cup_offsets_m: vec![[0.0; 2]; scene.ids.cups.len()],
        servo_gain_scale: [1.0; 6],
        table_restitution: solref_restitution(n.table.1),
        cup_restitution: n.cup_surfaces.first().map_or(0.0, |c| solref_restitution(c.1)),
        command_latency_s: 0.0,
        release_jitter_s: 0.0,
        camera_offset_m: [0.0; 3],
        camera_rotation_rad: [0.0; 3],
        image_noise_sigma: 0.0,
        image_brightness: 1.0,
        encoder: EncoderNoise::NONE,
    })
}

/// Puts the nominal values back (a `nominal` episode after drawn ones):
/// [`apply`] of the [`stock_draw`].
pub fn restore(scene: &mut Scene) -> Result<()> {
    let draw = stock_draw(scene)?;
    apply(scene, &draw)
}
