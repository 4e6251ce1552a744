//! The world's side of imperfect sensors and actuators, as pure building
//! blocks: encoder noise, a command delay line and the camera image's noise
//! and brightness. Their parameters are drawn per episode
//! ([`crate::world::uncertainty::WorldDraw`]); the per-reading noise comes from a
//! ChaCha8 stream of the episode seed of its own ([`episode_rng`]), so the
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
fn uniforms(rng: &mut impl Rng) -> (f64, f64) {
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

/// What the camera makes of a rendered image: every channel scaled by
/// `brightness` (the room's light against the nominal), plus white Gaussian
/// noise of `noise_sigma` grey levels per channel and pixel, rounded and
/// clamped to 0–255. `brightness = 1` and `noise_sigma = 0` leave the image
/// as it is (and draw nothing from `rng`).
///
/// The levels are those of [`normal_pair`]'s numbers, bit for bit, though
/// most are rounded from [`box_muller::approx`]'s: where its bound cannot
/// cross a rounding boundary the rounded level is the same, and elsewhere
/// (about one channel in a billion) the exact pair is made.
pub fn degrade(image: &mut image::RgbImage, noise_sigma: f64, brightness: f64, rng: &mut impl Rng) {
    if noise_sigma == 0.0 && brightness == 1.0 {
        return;
    }
    let buf: &mut [u8] = image;
    let level = |v: u8, n: f64| f64::from(v) * brightness + noise_sigma * n;
    if noise_sigma == 0.0 {
        for v in buf.iter_mut() {
            *v = grey(level(*v, 0.0));
        }
        return;
    }
    let mut blocks = buf.chunks_exact_mut(2 * box_muller::BLOCK);
    for block in &mut blocks {
        let (mut u1, mut u2) = ([0.0; box_muller::BLOCK], [0.0; box_muller::BLOCK]);
        for i in 0..box_muller::BLOCK {
            (u1[i], u2[i]) = uniforms(rng);
        }
        let near = box_muller::approx_block(&u1, &u2);
        if !settled_block(block, &near, noise_sigma, brightness) {
            for (i, pair) in block.chunks_exact_mut(2).enumerate() {
                let near = (near[0][i], near[1][i], near[2][i]);
                [pair[0], pair[1]] =
                    noisy_pair([pair[0], pair[1]], (u1[i], u2[i]), near, noise_sigma, brightness);
            }
        }
    }
    let mut pairs = blocks.into_remainder().chunks_exact_mut(2);
    for pair in &mut pairs {
        let (u1, u2) = uniforms(rng);
        let near = box_muller::approx(u1, u2);
        [pair[0], pair[1]] = noisy_pair([pair[0], pair[1]], (u1, u2), near, noise_sigma, brightness);
    }
    if let [last] = pairs.into_remainder() {
        *last = grey(level(*last, standard_normal(rng)));
    }
}

/// [`degrade`] as it was made before its fast path, libm's normal pair
/// for every two channels: the levels it must match bit for bit (its
/// tests), and the reference its speed is measured against
/// (`benches/noise.rs`).
pub fn degrade_with_libm(image: &mut image::RgbImage, noise_sigma: f64, brightness: f64, rng: &mut impl Rng) {
    if noise_sigma == 0.0 && brightness == 1.0 {
        return;
    }
    let level = |v: u8, n: f64| f64::from(v) * brightness + noise_sigma * n;
    let buf: &mut [u8] = image;
    let mut chunks = buf.chunks_exact_mut(2);
    for pair in &mut chunks {
        let (a, b) = normal_pair(rng);
        (pair[0], pair[1]) = (grey(level(pair[0], a)), grey(level(pair[1], b)));
    }
    if let [last] = chunks.into_remainder() {
        *last = grey(level(*last, standard_normal(rng)));
    }
}

/// A block's levels from the approximate pairs `near` ([`box_muller::
/// approx_block`]), if every one is sure to be the exact pair's (else the
/// block is left as it was): all at once, without branches.
fn settled_block(
    block: &mut [u8],
    near: &[[f64; box_muller::BLOCK]; 3],
    noise_sigma: f64,
    brightness: f64,
) -> bool {
    let level = |v: u8, n: f64| f64::from(v) * brightness + noise_sigma * n;
    let mut levels = [0u8; 2 * box_muller::BLOCK];
    let mut sure = true;
    for i in 0..box_muller::BLOCK {
        let spread = noise_sigma * near[2][i];
        for j in 0..2 {
            let (k, ok) = settled(level(block[2 * i + j], near[j][i]), spread);
            levels[2 * i + j] = k;
            sure &= ok;
        }
    }
    if sure {
        block.copy_from_slice(&levels);
    }
    sure
}

/// Two channels' levels with the noise of [`box_muller::exact`]`(u1, u2)`,
/// from its approximation `near` ([`box_muller::approx`]) where that is
/// sure to round the same.
fn noisy_pair(
    v: [u8; 2],
    (u1, u2): (f64, f64),
    near: (f64, f64, f64),
    noise_sigma: f64,
    brightness: f64,
) -> [u8; 2] {
    let level = |v: u8, n: f64| f64::from(v) * brightness + noise_sigma * n;
    let (a, b, r) = near;
    let spread = noise_sigma * r;
    let ((x, x_sure), (y, y_sure)) = (settled(level(v[0], a), spread), settled(level(v[1], b), spread));
    if x_sure && y_sure {
        return [x, y];
    }
    let (a, b) = box_muller::exact(u1, u2);
    [grey(level(v[0], a)), grey(level(v[1], b))]
}

/// The grey level of `x` (from an approximate normal number of radius
/// `spread / σ`), and whether the exact number's level is sure to be the
/// same: `x` is farther from a rounding boundary than the approximation's
/// bound (σ r [`box_muller::RELATIVE_BOUND`]) and the roundings of the
/// products and sums between (under 1e-15 of the magnitudes; 1e-12
/// claimed). A level below 0.5 is 0, above 254.5 is 255. Branch-free.
fn settled(x: f64, spread: f64) -> (u8, bool) {
    // The nearest integer, by adding and taking away 1.5 · 2⁵² (a tie may
    // go either way: the test below refuses it).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let margin = spread * box_muller::RELATIVE_BOUND + 1e-12 * (1.0 + x.abs() + spread);
    let k = ((x + ROUND) - ROUND).clamp(0.0, 255.0);
    // Exact: x and k are within a factor of two, or k is 0 (or far).
    let d = x - k;
    let below = (k == 0.0) | (d > margin - 0.5);
    let above = (k == 255.0) | (d < 0.5 - margin);
    (k as i32 as u8, below & above)
}

/// `x` rounded (half away from zero) and clamped to a grey level.
fn grey(x: f64) -> u8 {
    x.round().clamp(0.0, 255.0) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean_std(v: &[f64]) -> (f64, f64) {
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

    #[test]
    fn degraded_levels_are_libm_s_bit_for_bit() {
        let (w, h) = (321, 241); // an odd number of channels: the remainder too
        let mut rng = episode_rng(3, ENCODER_STREAM);
        let image =
            image::RgbImage::from_fn(w, h, |_, _| image::Rgb([0, 0, 0].map(|_: u8| rng.random::<u8>())));
        // Brightness 1.5 puts every odd level on a rounding boundary, and a
        // tiny sigma keeps it there: the exact path decides those.
        for (sigma, brightness) in [
            (1.7, 1.12),
            (0.5, 0.8),
            (3.0, 1.0),
            (25.0, 1.3),
            (1e-13, 1.5),
            (1e-9, 1.5),
        ] {
            for seed in 0..3 {
                let (mut fast, mut exact) = (image.clone(), image.clone());
                degrade(&mut fast, sigma, brightness, &mut episode_rng(seed, IMAGE_STREAM));
                degrade_with_libm(
                    &mut exact,
                    sigma,
                    brightness,
                    &mut episode_rng(seed, IMAGE_STREAM),
                );
                assert!(
                    fast == exact,
                    "sigma {sigma}, brightness {brightness}, seed {seed}"
                );
            }
        }
        let sure = |x: f64| Some(settled(x, 2.0)).filter(|s| s.1).map(|s| s.0);
        for boundary in [
            1.5 + 1e-13,
            0.5 - 1e-13,
            254.5 + 1e-13,
            0.49999999999999994,
            2.5,
            f64::NAN,
        ] {
            assert!(!settled(boundary, 1e-13).1, "{boundary}: the exact path");
        }
        assert_eq!(
            (sure(1.2), sure(-7.0), sure(0.4), sure(254.6), sure(1e9)),
            (Some(1), Some(0), Some(0), Some(255), Some(255))
        );
    }

    /// Where the approximate and the exact number round to different
    /// levels (sigma set to put the exact one on 0.5), the level is the
    /// exact one's.
    #[test]
    fn on_a_rounding_boundary_the_exact_number_decides() {
        let mut rng = episode_rng(5, IMAGE_STREAM);
        let mut checked = 0;
        while checked < 200 {
            let (u1, u2) = uniforms(&mut rng);
            let (a, _) = box_muller::exact(u1, u2);
            let (c, _, _) = box_muller::approx(u1, u2);
            let sigma = 0.5 / a;
            if a == c || sigma.is_nan() || sigma <= 0.0 || sigma * a != 0.5 || (sigma * c).round() == 1.0 {
                continue;
            }
            // The approximation alone would give 0 here.
            let near = box_muller::approx(u1, u2);
            assert_eq!(
                noisy_pair([0, 0], (u1, u2), near, sigma, 1.0)[0],
                1,
                "u1 {u1}, u2 {u2}"
            );
            checked += 1;
        }
    }

    #[test]
    fn a_degraded_flat_image_has_the_drawn_brightness_and_noise() {
        let flat = image::RgbImage::from_pixel(200, 150, image::Rgb([100, 120, 140]));
        let run = |seed| {
            let mut img = flat.clone();
            degrade(&mut img, 2.5, 1.1, &mut episode_rng(seed, IMAGE_STREAM));
            img
        };
        let img = run(5);
        assert_eq!(img, run(5), "same seed, same image");
        assert_ne!(img, run(6));
        for (c, v0) in [100.0, 120.0, 140.0].into_iter().enumerate() {
            let v: Vec<f64> = img.pixels().map(|p| f64::from(p[c])).collect();
            let (m, s) = mean_std(&v);
            assert!((m - 1.1 * v0).abs() < 0.05, "channel {c}: mean {m}");
            // Rounding to whole grey levels adds 1/12 to the variance.
            let expected = (2.5f64.powi(2) + 1.0 / 12.0).sqrt();
            assert!((s - expected).abs() < 0.05, "channel {c}: std {s} vs {expected}");
        }
        // Clamped at both ends.
        let mut bright = image::RgbImage::from_pixel(10, 10, image::Rgb([250, 3, 128]));
        degrade(&mut bright, 20.0, 1.2, &mut episode_rng(1, IMAGE_STREAM));
        assert!(bright.pixels().any(|p| p[0] == 255) && bright.pixels().any(|p| p[1] == 0));
        let mut same = flat.clone();
        degrade(&mut same, 0.0, 1.0, &mut episode_rng(1, IMAGE_STREAM));
        assert_eq!(same, flat, "the identity leaves the image alone");
        let mut dim = flat.clone();
        degrade(&mut dim, 0.0, 0.5, &mut episode_rng(1, IMAGE_STREAM));
        assert_eq!(dim.get_pixel(3, 3), &image::Rgb([50, 60, 70]));
    }
}
