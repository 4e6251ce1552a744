//! The seeded ball-placement generator shared by every command and episode.
//!
//! `--seed S` puts the balls at random spots on the table, on the robot's
//! side, inside the UR3's reach for a top-down grasp, apart from each other
//! and clear of the robot and the cups. ChaCha8 keeps the sequence identical
//! on every machine.

use crate::error::{Error, Result};
use crate::layout::{Layout, Rack};
use crate::plant::{BallKind, NUM_BALLS, Scene};
use crate::world::uncertainty::{self, WorldSpec};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Where balls may be placed, in the robot base frame.
#[derive(Debug, Clone, Copy)]
pub struct PlacementConfig {
    /// Horizontal distance from the base axis (m): the top-down grasp's reach.
    pub min_radius: f64,
    pub max_radius: f64,
    /// Bearing from +x (towards the cups), radians, symmetric.
    pub max_bearing: f64,
    /// Free gap between the balls' surfaces (m).
    pub min_gap: f64,
    /// Largest |y| of a ball's centre (m): on the table, clear of its edge.
    pub max_abs_y: f64,
}

impl Default for PlacementConfig {
    fn default() -> Self {
        PlacementConfig {
            min_radius: 0.22,
            max_radius: 0.38,
            max_bearing: 65f64.to_radians(),
            min_gap: 0.04,
            max_abs_y: f64::INFINITY,
        }
    }
}

/// Ball centres for `seed`, resting on the table top.
pub fn ball_positions(seed: u64, ball: BallKind, cfg: &PlacementConfig) -> Result<[Vector3<f64>; NUM_BALLS]> {
    if !(cfg.min_radius > 0.0 && cfg.max_radius > cfg.min_radius && cfg.max_bearing > 0.0) {
        return Err(Error::InvalidArgument {
            name: "placement region",
            value: format!("{cfg:?}"),
            expected: "0 < min_radius < max_radius and max_bearing > 0",
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = ball.radius();
    let mut out = [Vector3::zeros(); NUM_BALLS];
    for i in 0..NUM_BALLS {
        out[i] = free_spot(&mut rng, cfg, r, &out[..i])?;
    }
    Ok(out)
}

/// A resting spot for a ball of radius `r` in the placement region, at
/// least `2r + min_gap` from every ball of `others` and within
/// `max_abs_y`; drawn (uniform over the annular sector's area) until one
/// fits.
pub fn free_spot(
    rng: &mut ChaCha8Rng,
    cfg: &PlacementConfig,
    r: f64,
    others: &[Vector3<f64>],
) -> Result<Vector3<f64>> {
    for _ in 0..10_000 {
        let u: f64 = rng.random_range(0.0..1.0);
        let rho = (cfg.min_radius.powi(2) + u * (cfg.max_radius.powi(2) - cfg.min_radius.powi(2))).sqrt();
        let phi: f64 = rng.random_range(-cfg.max_bearing..cfg.max_bearing);
        let p = Vector3::new(rho * phi.cos(), rho * phi.sin(), r);
        let apart = others.iter().all(|q| (p - q).norm() >= 2.0 * r + cfg.min_gap);
        if apart && p.y.abs() <= cfg.max_abs_y {
            return Ok(p);
        }
    }
    Err(Error::PlacementFailed { tries: 10_000 })
}

/// `cfg` kept on `scene`'s table: ball centres 3 cm in from its long edges.
pub fn on_table(cfg: &PlacementConfig, scene: &Scene) -> PlacementConfig {
    PlacementConfig {
        max_abs_y: cfg.max_abs_y.min(0.5 * scene.layout.table.spec().width - 0.03),
        ..*cfg
    }
}

/// Arm pose at the start of an episode: upright, out of the overhead
/// camera's view of the placement region.
pub const HOME_POSE: [f64; 6] = crate::plant::READY_POSE;

/// World set-up for an episode: reset, arm at home, balls placed for `seed`.
pub fn set_up(scene: &mut Scene, seed: u64, cfg: &PlacementConfig) -> Result<[Vector3<f64>; NUM_BALLS]> {
    // The model as compiled before the state is reset, so that a world an
    // episode has run on starts the next as a fresh one does: the reset's
    // first solve would otherwise start from the last draw's.
    if scene.drawn.take().is_some() {
        uncertainty::restore(scene)?;
    }
    scene.reset()?;
    // The world's parameters for this seed (world side; the brain is not told).
    scene.drawn = match &scene.world {
        WorldSpec::Nominal => None,
        WorldSpec::Drawn(config) => Some(config.draw(seed, scene.ball_kind, scene.ids.cups.len())),
        WorldSpec::Isolated(config, source) => {
            let stock = uncertainty::stock_draw(scene)?;
            Some(
                config
                    .draw(seed, scene.ball_kind, scene.ids.cups.len())
                    .isolate(*source, &stock),
            )
        }
    };
    if let Some(draw) = scene.drawn.clone() {
        uncertainty::apply(scene, &draw)?;
    }
    scene.set_arm_pose(&HOME_POSE);
    place_rack(scene, seed)?;
    let positions = ball_positions(seed, scene.ball_kind, &on_table(cfg, scene))?;
    for (i, p) in positions.iter().enumerate() {
        scene.place_ball(i, *p)?;
    }
    Ok(positions)
}

/// Stream of the episode's random generator that draws a random rack.
const RACK_STREAM: u64 = 11;

/// Puts the cups where the episode has them: at their spots (a random
/// rack: at seeded random spots), each moved by its drawn jitter.
fn place_rack(scene: &mut Scene, seed: u64) -> Result<()> {
    let layout = scene.layout;
    let spots = layout.spots();
    let mut offsets: Vec<[f64; 2]> = match layout.rack {
        Rack::Random => random_rack(seed, layout)?
            .iter()
            .zip(&spots)
            .map(|(p, s)| [p[0] - s[0], p[1] - s[1]])
            .collect(),
        _ => vec![[0.0; 2]; spots.len()],
    };
    if let Some(draw) = &scene.drawn {
        for (o, j) in offsets.iter_mut().zip(&draw.cup_offsets_m) {
            (o[0], o[1]) = (o[0] + j[0], o[1] + j[1]);
        }
    }
    uncertainty::move_cups(scene, &offsets)
}

/// A random rack's cups for `seed`: uniform over the far half of the table
/// (`Layout::random_area`), apart from each other, numbered nearest the
/// robot first (by x, then y), as a player would count them.
pub fn random_rack(seed: u64, layout: Layout) -> Result<Vec<[f64; 2]>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(RACK_STREAM);
    let (x, y_max, gap) = layout.random_area();
    let mut cups: Vec<[f64; 2]> = Vec::new();
    let mut tries = 0;
    while cups.len() < layout.cup_count() {
        tries += 1;
        if tries > 100_000 {
            return Err(Error::PlacementFailed { tries: tries - 1 });
        }
        let p = [rng.random_range(x[0]..x[1]), rng.random_range(-y_max..y_max)];
        if cups.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= gap) {
            cups.push(p);
        }
    }
    cups.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    Ok(cups)
}
