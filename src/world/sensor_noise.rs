//! The world's side of imperfect sensors and actuators, as pure building
//! blocks: encoder noise, a command delay line and the normal numbers of
//! the camera image's noise ([`crate::world::camera_noise`]). Their
//! parameters are drawn per episode
//! ([`crate::world::uncertainty::WorldDraw`]); the per-reading noise comes
//! from a ChaCha8 stream of the episode seed of its own ([`episode_rng`]), so the
//! same seed gives the same readings, bit for bit. The brain never sees any
//! of these values: it only gets the corrupted readings and images.

use crate::world::box_muller;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// ChaCha8 stream of the encoders' per-tick noise (the placement uses
/// stream 0 and the world's draw `0x0077_001d` of the same seed).
pub const ENCODER_STREAM: u64 = 0x0077_00e1;
/// ChaCha8 stream of the camera's per-pixel noise.
pub const IMAGE_STREAM: u64 = 0x0077_00e2;

/// The RNG of episode `seed` on `stream` (e.g. [`ENCODER_STREAM`],
/// [`IMAGE_STREAM`]): one per noise source, so that adding readings of one
/// source never shifts the numbers of another.
pub fn episode_rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// Two independent standard normal numbers (Box–Muller; `rand_distr` is not
/// a dependency).
pub fn normal_pair(rng: &mut impl Rng) -> (f64, f64) {
    let (u1, u2) = uniforms(rng);
    box_muller::exact(u1, u2)
}

/// The two uniform numbers of a [`normal_pair`]: u1 in (0, 1] (ln never
/// sees 0) and u2 in [0, 1).
pub(crate) fn uniforms(rng: &mut impl Rng) -> (f64, f64) {
    let u1 = 1.0 - rng.random::<f64>();
    (u1, rng.random::<f64>())
}

/// One standard normal number (the first of a [`normal_pair`]).
pub fn standard_normal(rng: &mut impl Rng) -> f64 {
    normal_pair(rng).0
}

/// White Gaussian noise of the joint and finger encoders (standard
/// deviations; 0 = a perfect encoder). Sources: `mjcf/realistic.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncoderNoise {
    /// Arm joint angles, rad.
    pub joint_angle_sigma_rad: f64,
    /// Arm joint speeds, rad/s.
    pub joint_velocity_sigma_rad_s: f64,
    /// Finger angles, rad.
    pub finger_angle_sigma_rad: f64,
}

impl EncoderNoise {
    /// No noise.
    pub const NONE: EncoderNoise = EncoderNoise {
        joint_angle_sigma_rad: 0.0,
        joint_velocity_sigma_rad_s: 0.0,
        finger_angle_sigma_rad: 0.0,
    };

    /// Every σ finite and ≥ 0; else the name of the first bad field.
    pub fn check(&self) -> std::result::Result<(), String> {
        for (name, v) in [
            ("joint_angle_sigma_rad", self.joint_angle_sigma_rad),
            ("joint_velocity_sigma_rad_s", self.joint_velocity_sigma_rad_s),
            ("finger_angle_sigma_rad", self.finger_angle_sigma_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("encoder.{name} = {v}: need a finite sigma >= 0"));
            }
        }
        Ok(())
    }

    /// The readings of one tick: true joint angles `q`, speeds `qd` and
    /// finger angles `fingers`, each plus its own Gaussian noise. Draws 16
    /// normal numbers (8 pairs) whatever the σ, so the stream stays aligned
    /// between worlds that differ in σ only.
    pub fn corrupt(
        &self,
        q: &[f64; 6],
        qd: &[f64; 6],
        fingers: &[f64; 3],
        rng: &mut impl Rng,
    ) -> ([f64; 6], [f64; 6], [f64; 3]) {
        let mut n = [0.0; 16];
        for pair in n.chunks_exact_mut(2) {
            (pair[0], pair[1]) = normal_pair(rng);
        }
        let q = std::array::from_fn(|i| q[i] + self.joint_angle_sigma_rad * n[i]);
        let qd = std::array::from_fn(|i| qd[i] + self.joint_velocity_sigma_rad_s * n[6 + i]);
        let f = std::array::from_fn(|i| fingers[i] + self.finger_angle_sigma_rad * n[12 + i]);
        (q, qd, f)
    }
}

/// A latency in whole control ticks of `timestep` s (rounded to the nearest
/// tick; a negative or non-finite latency counts as none).
pub fn latency_ticks(latency_s: f64, timestep: f64) -> usize {
    let t = (latency_s / timestep).round();
    if t.is_finite() && t > 0.0 { t as usize } else { 0 }
}

/// A delay line of `n` ticks for commands: each [`CommandDelay::push`]
/// returns the command pushed `n` pushes earlier; the first `n` pushes
/// return the initial command (what the actuators held before). `n = 0`
/// passes every command through at once.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandDelay<T: Clone> {
    queue: VecDeque<T>,
}

impl<T: Clone> CommandDelay<T> {
    /// A line of `ticks` ticks, full of `initial`.
    pub fn new(ticks: usize, initial: T) -> CommandDelay<T> {
        CommandDelay {
            queue: std::iter::repeat_n(initial, ticks).collect(),
        }
    }

    /// The delay in ticks.
    pub fn ticks(&self) -> usize {
        self.queue.len()
    }

    /// Feeds this tick's command in and returns the one that acts now.
    pub fn push(&mut self, command: T) -> T {
        if self.queue.is_empty() {
            return command;
        }
        self.queue.push_back(command);
        self.queue.pop_front().expect("a delay line of at least one tick")
    }

    /// Empties the line into `value` (world reset: nothing in flight).
    pub fn fill(&mut self, value: T) {
        for v in self.queue.iter_mut() {
            *v = value.clone();
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The mean and the sample standard deviation of `v`.
    pub(crate) fn mean_std(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        (
            m,
            (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
        )
    }

    #[test]
    fn normals_have_zero_mean_and_unit_spread() {
        let mut rng = episode_rng(1, ENCODER_STREAM);
        let v: Vec<f64> = (0..100_000).map(|_| standard_normal(&mut rng)).collect();
        let (m, s) = mean_std(&v);
        assert!(m.abs() < 0.01, "{m}");
        assert!((s - 1.0).abs() < 0.01, "{s}");
        assert!(v.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn streams_are_reproducible_and_apart() {
        let draw = |seed, stream| {
            let mut r = episode_rng(seed, stream);
            standard_normal(&mut r)
        };
        assert_eq!(
            draw(3, ENCODER_STREAM).to_bits(),
            draw(3, ENCODER_STREAM).to_bits()
        );
        assert_ne!(draw(3, ENCODER_STREAM), draw(4, ENCODER_STREAM));
        assert_ne!(draw(3, ENCODER_STREAM), draw(3, IMAGE_STREAM));
    }

    #[test]
    fn encoder_noise_has_the_configured_spread_per_channel() {
        let noise = EncoderNoise {
            joint_angle_sigma_rad: 1e-4,
            joint_velocity_sigma_rad_s: 7e-3,
            finger_angle_sigma_rad: 2e-3,
        };
        let (q, qd, f) = ([0.5; 6], [-1.0; 6], [0.2; 3]);
        let mut rng = episode_rng(9, ENCODER_STREAM);
        let (mut eq, mut ev, mut ef) = (vec![], vec![], vec![]);
        for _ in 0..20_000 {
            let (a, b, c) = noise.corrupt(&q, &qd, &f, &mut rng);
            eq.extend(a.iter().map(|x| x - 0.5));
            ev.extend(b.iter().map(|x| x + 1.0));
            ef.extend(c.iter().map(|x| x - 0.2));
        }
        for (e, sigma) in [(eq, 1e-4), (ev, 7e-3), (ef, 2e-3)] {
            let (m, s) = mean_std(&e);
            assert!(m.abs() < 0.02 * sigma, "{m} {sigma}");
            assert!((s / sigma - 1.0).abs() < 0.02, "{s} {sigma}");
        }
        let mut rng = episode_rng(9, ENCODER_STREAM);
        assert_eq!(EncoderNoise::NONE.corrupt(&q, &qd, &f, &mut rng), (q, qd, f));
        assert!(noise.check().is_ok());
        let bad = EncoderNoise {
            finger_angle_sigma_rad: -1e-3,
            ..noise
        };
        assert!(
            bad.check()
                .unwrap_err()
                .contains("encoder.finger_angle_sigma_rad")
        );
    }

    #[test]
    fn a_delay_line_returns_the_initial_value_then_each_input_n_ticks_later() {
        let mut d = CommandDelay::new(3, 0);
        assert_eq!(d.ticks(), 3);
        let out: Vec<i32> = (1..=8).map(|i| d.push(i)).collect();
        assert_eq!(out, [0, 0, 0, 1, 2, 3, 4, 5]);
        d.fill(-1);
        assert_eq!((d.push(9), d.push(10), d.push(11), d.push(12)), (-1, -1, -1, 9));
        let mut through = CommandDelay::new(0, [0.0; 6]);
        assert_eq!(through.push([1.0; 6]), [1.0; 6]);
        assert_eq!(through.push([2.0; 6]), [2.0; 6]);
        let mut one = CommandDelay::new(1, 'a');
        assert_eq!((one.push('b'), one.push('c')), ('a', 'b'));
    }

    #[test]
    fn latencies_round_to_whole_ticks() {
        assert_eq!(latency_ticks(0.002, 0.001), 2);
        assert_eq!(latency_ticks(0.0074, 0.001), 7);
        assert_eq!(latency_ticks(0.0076, 0.001), 8);
        assert_eq!(latency_ticks(0.0, 0.001), 0);
        assert_eq!(latency_ticks(-0.01, 0.001), 0);
        assert_eq!(latency_ticks(f64::NAN, 0.001), 0);
    }
}
