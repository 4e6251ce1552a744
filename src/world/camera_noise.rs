//! What the camera makes of a rendered image: the room's brightness and
//! the sensor's noise, rounded to grey levels. The noise's normal numbers
//! are Box–Muller's from the episode's image stream
//! ([`crate::world::sensor_noise::IMAGE_STREAM`]); most levels are rounded from
//! [`box_muller::approx`]'s pairs, and libm's exact pair is made only
//! where a level could round the other way, so the levels are libm's bit
//! for bit ([`degrade_with_libm`], the reference) at less than half its
//! cost.

use crate::world::box_muller::{self, BLOCK};
use crate::world::sensor_noise::{normal_pair, standard_normal, uniforms};
use rand::Rng;

/// The camera's brightness (against the nominal light) and its noise
/// (grey levels, one σ).
#[derive(Debug, Clone, Copy)]
struct Exposure {
    noise_sigma: f64,
    brightness: f64,
}

impl Exposure {
    /// The camera's exposure, or `None` where it leaves an image as it is
    /// (`brightness = 1`, `noise_sigma = 0`).
    fn acting(noise_sigma: f64, brightness: f64) -> Option<Exposure> {
        (noise_sigma != 0.0 || brightness != 1.0).then_some(Exposure {
            noise_sigma,
            brightness,
        })
    }

    /// The level (before rounding) of a channel rendered `v` with the
    /// normal number `n`.
    fn level(self, v: u8, n: f64) -> f64 {
        f64::from(v) * self.brightness + self.noise_sigma * n
    }

    /// That level rounded (half away from zero) and clamped to 0–255.
    fn grey(self, v: u8, n: f64) -> u8 {
        self.level(v, n).round().clamp(0.0, 255.0) as u8
    }
}

/// Every channel scaled by `brightness`, plus white Gaussian noise of
/// `noise_sigma` grey levels per channel and pixel, rounded and clamped to
/// 0–255: the levels of [`normal_pair`]'s numbers, two channels a pair.
/// `brightness = 1` and `noise_sigma = 0` leave the image as it is (and
/// draw nothing from `rng`).
pub fn degrade(image: &mut image::RgbImage, noise_sigma: f64, brightness: f64, rng: &mut impl Rng) {
    let Some(e) = Exposure::acting(noise_sigma, brightness) else {
        return;
    };
    let buf: &mut [u8] = image;
    if noise_sigma == 0.0 {
        buf.iter_mut().for_each(|v| *v = e.grey(*v, 0.0));
        return;
    }
    let mut blocks = buf.chunks_exact_mut(2 * BLOCK);
    for block in &mut blocks {
        noisy_block(block, e, rng);
    }
    let mut pairs = blocks.into_remainder().chunks_exact_mut(2);
    for pair in &mut pairs {
        let (u1, u2) = uniforms(rng);
        noisy_pair(pair, (u1, u2), box_muller::approx(u1, u2), e);
    }
    if let [last] = pairs.into_remainder() {
        *last = e.grey(*last, standard_normal(rng));
    }
}

/// [`degrade`] as it was made before its fast path, libm's normal pair
/// for every two channels: the levels it must match bit for bit (its
/// tests), and the reference its speed is measured against
/// (`benches/noise.rs`).
pub fn degrade_with_libm(image: &mut image::RgbImage, noise_sigma: f64, brightness: f64, rng: &mut impl Rng) {
    let Some(e) = Exposure::acting(noise_sigma, brightness) else {
        return;
    };
    let buf: &mut [u8] = image;
    let mut chunks = buf.chunks_exact_mut(2);
    for pair in &mut chunks {
        let (a, b) = normal_pair(rng);
        (pair[0], pair[1]) = (e.grey(pair[0], a), e.grey(pair[1], b));
    }
    if let [last] = chunks.into_remainder() {
        *last = e.grey(*last, standard_normal(rng));
    }
}

/// [`BLOCK`] pairs of channels: from their approximate pairs all at once
/// where every level is settled, else pair by pair.
fn noisy_block(block: &mut [u8], e: Exposure, rng: &mut impl Rng) {
    let (mut u1, mut u2) = ([0.0; BLOCK], [0.0; BLOCK]);
    for i in 0..BLOCK {
        (u1[i], u2[i]) = uniforms(rng);
    }
    let near = box_muller::approx_block(&u1, &u2);
    if !settled_block(block, &near, e) {
        for (i, pair) in block.chunks_exact_mut(2).enumerate() {
            noisy_pair(pair, (u1[i], u2[i]), (near[0][i], near[1][i], near[2][i]), e);
        }
    }
}

/// A block's levels from its approximate pairs `near` ([`box_muller::
/// approx_block`]), if every one is sure to be the exact pair's (else the
/// block is left as it was): all at once, without branches.
fn settled_block(block: &mut [u8], near: &[[f64; BLOCK]; 3], e: Exposure) -> bool {
    let mut levels = [0u8; 2 * BLOCK];
    let mut sure = true;
    for i in 0..BLOCK {
        let v = [block[2 * i], block[2 * i + 1]];
        let (k, ok) = settled_pair(v, (near[0][i], near[1][i], near[2][i]), e);
        levels[2 * i..2 * i + 2].copy_from_slice(&k);
        sure &= ok;
    }
    if sure {
        block.copy_from_slice(&levels);
    }
    sure
}

/// Two channels' levels with the noise of [`box_muller::exact`]`(u1, u2)`,
/// from its approximation `near` ([`box_muller::approx`]) where that is
/// sure to round the same.
fn noisy_pair(pair: &mut [u8], (u1, u2): (f64, f64), near: (f64, f64, f64), e: Exposure) {
    let (k, sure) = settled_pair([pair[0], pair[1]], near, e);
    (pair[0], pair[1]) = if sure {
        (k[0], k[1])
    } else {
        let (a, b) = box_muller::exact(u1, u2);
        (e.grey(pair[0], a), e.grey(pair[1], b))
    };
}

/// Two channels rendered `v` with the approximate pair `near` (its two
/// numbers and their radius): their levels, and whether both are sure to
/// be the exact pair's ([`settled`]).
#[inline(always)]
fn settled_pair(v: [u8; 2], (a, b, r): (f64, f64, f64), e: Exposure) -> ([u8; 2], bool) {
    let spread = e.noise_sigma * r;
    let ((x, x_sure), (y, y_sure)) = (
        settled(e.level(v[0], a), spread),
        settled(e.level(v[1], b), spread),
    );
    ([x, y], x_sure & y_sure)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::sensor_noise::tests::mean_std;
    use crate::world::sensor_noise::{ENCODER_STREAM, IMAGE_STREAM, episode_rng};
    use rand::RngExt;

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
            let mut pair = [0, 0];
            noisy_pair(
                &mut pair,
                (u1, u2),
                near,
                Exposure {
                    noise_sigma: sigma,
                    brightness: 1.0,
                },
            );
            assert_eq!(pair[0], 1, "u1 {u1}, u2 {u2}");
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
