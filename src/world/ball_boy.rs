//! What the people around the table do between throws: a cup that was hit
//! is taken away once the ball has settled in it, and the ball boy puts a
//! thrown ball back at a random spot on the robot's side of the table.

use crate::error::Result;
use crate::plant::NUM_BALLS;
use crate::world::World;
use crate::world::placement::{self, PlacementConfig};
use crate::world::uncertainty;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Where a taken cup goes: under the floor, out of every camera's view
/// and out of reach of every ball.
const AWAY: f64 = -5.0;

/// Stream of the episode's generator for the ball boy's spots.
const BALL_BOY_STREAM: u64 = 13;

impl World {
    /// Takes cup `k` off the table (with the ball in it).
    pub fn take_away_cup(&mut self, k: usize) -> Result<()> {
        let count = self.scene.ids.cups.len();
        crate::plant::check_cup(k, count)?;
        uncertainty::lower_cup(&mut self.scene, k, AWAY)?;
        self.scene.sim.forward()
    }

    /// The cups still on the table.
    pub fn cups_left(&self) -> Vec<usize> {
        let s = &self.scene;
        (0..s.ids.cups.len())
            .filter(|&k| s.sim.site_pose(s.ids.cups[k].base).translation.vector.z > AWAY / 2.0)
            .collect()
    }

    /// Puts ball `i` at rest at a random spot of the placement region (the
    /// robot's side, in reach), apart from the other balls on the table:
    /// the `n`-th return of episode `seed`.
    pub fn return_ball(&mut self, i: usize, seed: u64, n: u64) -> Result<Vector3<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ n.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        rng.set_stream(BALL_BOY_STREAM);
        let cfg = placement::on_table(&PlacementConfig::default(), &self.scene);
        let others: Vec<Vector3<f64>> = (0..NUM_BALLS)
            .filter(|&j| j != i)
            .map(|j| self.scene.true_ball_position(j))
            .collect();
        let p = placement::free_spot(&mut rng, &cfg, self.scene.ball_kind.radius(), &others)?;
        self.scene.place_ball(i, p)?;
        Ok(p)
    }
}
