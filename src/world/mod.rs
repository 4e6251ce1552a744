//! The world: the true simulation, its seeded uncertainty, the set-up of an
//! episode and the scoring. Only the world, the harness and tests reach
//! ground truth; a brain gets the world as a `&mut dyn Body` and nothing else.
//!
//! The true [`Scene`] is a private field: no path from the brain's side
//! leads to it.
//!
//! ```compile_fail,E0616
//! fn peek(world: &beerpong::world::World) {
//!     let _ = &world.scene; // private: the true simulation
//! }
//! ```

mod ball_boy;
pub mod box_muller;
pub mod camera_noise;
pub mod placement;
pub mod rerack;
pub mod scoring;
pub mod sensor_noise;
pub mod uncertainty;

use crate::error::{Error, Result};
use crate::io::{Body, Command, Observation, Window};
use crate::mujoco::{Renderer, View};
use crate::plant::{BallKind, NUM_BALLS, Scene};
use image::RgbImage;
use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use sensor_noise::{CommandDelay, ENCODER_STREAM, EncoderNoise, IMAGE_STREAM, episode_rng, latency_ticks};
use uncertainty::{WorldDraw, WorldSpec};

/// The robot's sensors and actuators as the world runs them in an episode:
/// the encoders' noise, the command latency, the camera's noise and
/// brightness, each with the episode's own random stream.
#[derive(Debug, Clone)]
struct Sensors {
    encoder: EncoderNoise,
    encoder_rng: ChaCha8Rng,
    delay: CommandDelay<Command>,
    image_noise_sigma: f64,
    image_brightness: f64,
    image_rng: ChaCha8Rng,
    /// The readings of the last tick (what `observe` returns until the next).
    reading: Observation,
}

impl Sensors {
    /// For episode `seed` under `draw` (`None`: exact sensors, no latency).
    fn new(scene: &Scene, seed: u64, draw: Option<&WorldDraw>) -> Sensors {
        let dt = scene.sim.model().timestep();
        let ticks = draw.map_or(0, |d| latency_ticks(d.command_latency_s, dt));
        // Before the robot's first command its controller holds still.
        let idle = Command::hold(scene.joints().fingers);
        let encoder = draw.map_or(EncoderNoise::NONE, |d| d.encoder);
        let mut encoder_rng = episode_rng(seed, ENCODER_STREAM);
        Sensors {
            reading: noisy(scene, &encoder, &mut encoder_rng),
            encoder,
            encoder_rng,
            delay: CommandDelay::new(ticks, idle),
            image_noise_sigma: draw.map_or(0.0, |d| d.image_noise_sigma),
            image_brightness: draw.map_or(1.0, |d| d.image_brightness),
            image_rng: episode_rng(seed, IMAGE_STREAM),
        }
    }

    /// Reads the encoders (with their noise) after a step.
    fn read(&mut self, scene: &Scene) {
        self.reading = noisy(scene, &self.encoder, &mut self.encoder_rng);
    }
}

/// The scene's exact readings with the encoders' noise on them.
fn noisy(scene: &Scene, encoder: &EncoderNoise, rng: &mut ChaCha8Rng) -> Observation {
    let exact = scene.observation();
    let (q, qd, fingers) = encoder.corrupt(&exact.q, &exact.qd, &exact.fingers, rng);
    Observation {
        q,
        qd,
        fingers,
        ..exact
    }
}

/// Longest episode a brain may run (simulated s) before it is stopped
/// (a game sets its own, [`World::set_time_limit`]).
pub const EPISODE_LIMIT_S: f64 = 120.0;

/// The true world: its simulation, its overhead camera, its draws.
pub struct World {
    scene: Scene,
    camera: Option<Renderer>,
    sensors: Sensors,
    time_limit_s: f64,
    /// Wall time spent stepping (the world's physics and sensors, no brain).
    stepping: std::time::Duration,
    /// Wall time its camera spent making the images asked for (rendering
    /// and the sensor's noise).
    imaging: std::time::Duration,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("ball", &self.scene.ball_kind)
            .field("camera", &self.camera.is_some())
            .finish()
    }
}

impl World {
    /// The stock world for a ball, without a camera.
    pub fn load(ball: BallKind, spec: WorldSpec) -> Result<World> {
        World::load_layout(ball, crate::layout::Layout::default(), spec)
    }

    /// The world for `ball` on `layout` (table and rack) in `spec`.
    pub fn load_layout(ball: BallKind, layout: crate::layout::Layout, spec: WorldSpec) -> Result<World> {
        let mut scene = Scene::load_layout(ball, layout)?;
        scene.world = spec;
        Ok(World::new(scene))
    }

    /// A world around a loaded scene (e.g. one a test changed), without a camera.
    pub fn new(scene: Scene) -> World {
        let sensors = Sensors::new(&scene, 0, None);
        World {
            scene,
            camera: None,
            sensors,
            time_limit_s: EPISODE_LIMIT_S,
            stepping: std::time::Duration::ZERO,
            imaging: std::time::Duration::ZERO,
        }
    }

    /// The simulated time after which a brain is stopped
    /// ([`Error::TimeLimit`]).
    pub fn set_time_limit(&mut self, seconds: f64) {
        self.time_limit_s = seconds;
    }

    /// Gives the world its overhead camera (needs OpenGL).
    pub fn with_camera(mut self) -> Result<World> {
        self.camera = Some(Renderer::new(self.scene.sim.model())?);
        Ok(self)
    }

    /// Sets up episode `seed`: reset, parameters drawn, arm at home, balls
    /// placed. Returns where the balls are (ground truth).
    pub fn set_up(&mut self, seed: u64) -> Result<[Vector3<f64>; NUM_BALLS]> {
        let balls = placement::set_up(&mut self.scene, seed, &placement::PlacementConfig::default())?;
        self.sensors = Sensors::new(&self.scene, seed, self.scene.drawn.as_ref());
        Ok(balls)
    }

    pub fn ball_kind(&self) -> BallKind {
        self.scene.ball_kind
    }

    /// What the last set-up drew (`None` in the nominal world).
    pub fn drawn(&self) -> Option<&WorldDraw> {
        self.scene.drawn.as_ref()
    }

    /// Ground truth, for the harness, scoring and tests (never a brain).
    pub fn truth(&self) -> &Scene {
        &self.scene
    }

    /// Ground truth to change (world-only changes in tests, harness set-up).
    pub fn truth_mut(&mut self) -> &mut Scene {
        &mut self.scene
    }

    /// Wall time (s) this world has spent stepping its physics and reading
    /// its sensors since it was made: the episode's cost without a brain.
    pub fn stepping_seconds(&self) -> f64 {
        self.stepping.as_secs_f64()
    }

    /// Wall time (s) this world's camera has spent making the images a
    /// brain asked for (rendering them and the sensor's noise) since it was
    /// made: the world's side of the brain's looks, which a real camera
    /// makes in hardware and this one on the CPU (llvmpipe).
    pub fn imaging_seconds(&self) -> f64 {
        self.imaging.as_secs_f64()
    }

    /// The ball the hand holds, if any (ground truth).
    pub fn held_ball(&self) -> Option<usize> {
        self.scene.held_ball()
    }
}

impl Body for World {
    fn period(&self) -> f64 {
        self.scene.sim.model().timestep()
    }

    fn observe(&self) -> Observation {
        self.sensors.reading
    }

    fn send(&mut self, command: &Command) -> Result<()> {
        if self.scene.sim.time() > self.time_limit_s {
            return Err(Error::TimeLimit {
                limit_s: self.time_limit_s,
            });
        }
        // The UR controller rejects a set-point beyond a limit when it
        // arrives, not when it takes effect.
        self.scene.check_command(command)?;
        let start = std::time::Instant::now();
        let acting = self.sensors.delay.push(*command);
        self.scene.step_under(&acting)?;
        self.sensors.read(&self.scene);
        self.stepping += start.elapsed();
        Ok(())
    }

    fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<RgbImage> {
        let Some(renderer) = self.camera.as_mut() else {
            return Err(Error::NoCamera {
                what: "this world (made without with_camera)",
            });
        };
        let start = std::time::Instant::now();
        let overhead = self.scene.ids.overhead;
        let view = View::Fixed(overhead);
        let (mut image, _) = renderer.render_window(&self.scene.sim, view, (width, height), window, false)?;
        let s = &mut self.sensors;
        camera_noise::degrade(
            &mut image,
            s.image_noise_sigma,
            s.image_brightness,
            &mut s.image_rng,
        );
        self.imaging += start.elapsed();
        Ok(image)
    }
}
