//! Box–Muller's normal numbers, exactly (libm's `ln`, `sqrt`, `sin_cos`)
//! and approximately, with a bound on how far the approximation can lie
//! from the exact pair. A reading that is rounded to whole levels (a
//! camera's grey levels) needs the exact numbers only where the bound
//! straddles a rounding boundary: there, and only there, the exact pair is
//! made, so the rounded readings are the exact ones, bit for bit, at a
//! fraction of libm's cost.

use std::f64::consts::{LN_2, SQRT_2, TAU};

/// The relative bound of [`approx`]'s numbers against [`exact`]'s: its
/// error is under 2e-13 of `r` (the pair's radius), from the polynomials'
/// remainders (`ln` 1e-15 relative, `sin`/`cos` 1e-15 absolute), libm's
/// own half-ulp to one-ulp errors and the roundings between; a thousand
/// times that is claimed, so that an oversight in the sum still falls
/// inside it (the unit tests measure the error over a million pairs).
pub const RELATIVE_BOUND: f64 = 2e-10;

/// Box–Muller's pair from `u1` in (0, 1] and `u2` in [0, 1), with libm.
pub fn exact(u1: f64, u2: f64) -> (f64, f64) {
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    (r * c, r * s)
}

/// [`exact`]'s pair to within `RELATIVE_BOUND` times the returned radius
/// (the third number), for the `u1` in (0, 1] and `u2` in [0, 1) of
/// a uniform generator (normal numbers: `u1` ≥ 2⁻⁵³).
#[inline(always)]
pub fn approx(u1: f64, u2: f64) -> (f64, f64, f64) {
    let r = (-2.0 * ln(u1)).sqrt();
    let (s, c) = sin_cos(TAU * u2);
    (r * c, r * s, r)
}

/// Pairs to a block of [`approx_block`].
pub const BLOCK: usize = 16;

/// [`approx`] of each `(u1[i], u2[i])`: the pairs' first numbers, second
/// numbers and radii. Branch-free, so that the compiler works on several
/// pairs at once (its polynomials are long chains, slow one at a time).
pub fn approx_block(u1: &[f64; BLOCK], u2: &[f64; BLOCK]) -> [[f64; BLOCK]; 3] {
    let mut out = [[0.0; BLOCK]; 3];
    for i in 0..BLOCK {
        let (a, b, r) = approx(u1[i], u2[i]);
        (out[0][i], out[1][i], out[2][i]) = (a, b, r);
    }
    out
}

/// ln(u) for a positive normal `u`, to 1e-15 relative: u = m 2^e with m
/// in [√½, √2), and ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| ≤ 0.172,
/// by its series to s¹⁷ (the rest is under 1e-15 of the first term). The
/// relative error holds near u = 1 too (e = 0 there, m - 1 exact).
#[inline(always)]
fn ln(u: f64) -> f64 {
    let bits = u.to_bits();
    // The biased exponent n as a float, exactly: 2⁵² + n less 2⁵² + 1023.
    let e = f64::from_bits(0x4330_0000_0000_0000 | (bits >> 52)) - (4_503_599_627_370_496.0 + 1023.0);
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let big = m > SQRT_2;
    let (m, e) = if big { (m * 0.5, e + 1.0) } else { (m, e) };
    let s = (m - 1.0) / (m + 1.0);
    e * LN_2 + 2.0 * s * horner(s * s, &LN)
}

/// 1 / (2k + 1): the series of atanh(s) / s in z = s², to z⁸.
const LN: [f64; 9] = [
    1.0,
    1.0 / 3.0,
    1.0 / 5.0,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
    1.0 / 17.0,
];

/// π/2 in two parts: `PIO2_HI` has 33 significant bits, so that k ·
/// `PIO2_HI` is exact for the k ≤ 4 of an angle in [0, 2π).
const PIO2_HI: f64 = 1.570_796_326_734_125_6;
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;

/// Taylor coefficients of sin x / x and of cos x in z = x²: (-1)^k / (2k+1)!
/// and (-1)^k / (2k)!, to x¹⁵ and x¹⁶.
const SIN: [f64; 8] = [
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];
const COS: [f64; 9] = [
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// The polynomial with coefficients `c` (constant first) at `z` (Horner).
#[inline(always)]
fn horner<const N: usize>(z: f64, c: &[f64; N]) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * z + k)
}

/// (sin θ, cos θ) for θ in [0, 2π], to 1e-15 absolute: θ less its nearest
/// multiple k of π/2 (|x| ≤ π/4, exact to an ulp), then their Taylor
/// polynomials to x¹⁵ and x¹⁶ (remainders under 1e-16 at π/4), turned by
/// k quarter turns. Branch-free (selects).
#[inline(always)]
fn sin_cos(theta: f64) -> (f64, f64) {
    // The nearest integer, by adding and taking away 1.5 · 2⁵².
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (theta * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let x = (theta - k * PIO2_HI) - k * PIO2_LO;
    let z = x * x;
    let (s, c) = (x * horner(z, &SIN), horner(z, &COS));
    let q = if k >= 4.0 { k - 4.0 } else { k };
    let (s, c) = if q == 1.0 || q == 3.0 { (c, s) } else { (s, c) };
    let s = if q >= 2.0 { -s } else { s };
    let c = if q == 1.0 || q == 2.0 { -c } else { c };
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use std::f64::consts::FRAC_1_SQRT_2;

    fn uniforms(n: usize, seed: u64) -> Vec<(f64, f64)> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| (1.0 - rng.random::<f64>(), rng.random::<f64>()))
            .collect()
    }

    /// The largest error over `pairs`, relative to the radius.
    fn worst(pairs: &[(f64, f64)]) -> f64 {
        let mut worst: f64 = 0.0;
        for &(u1, u2) in pairs {
            let (a, b) = exact(u1, u2);
            let (c, d, r) = approx(u1, u2);
            if r > 0.0 {
                worst = worst.max((a - c).abs().max((b - d).abs()) / r);
            } else {
                assert_eq!((a, b), (0.0, 0.0));
            }
        }
        worst
    }

    #[test]
    fn the_approximation_is_within_a_thousandth_of_its_bound() {
        let measured = worst(&uniforms(1_000_000, 11));
        assert!(measured < RELATIVE_BOUND / 1000.0, "{measured:e}");
    }

    #[test]
    fn the_bound_holds_at_the_ends_and_the_quadrant_edges() {
        let ulp = f64::EPSILON / 2.0;
        let mut u1s = vec![
            1.0,
            1.0 - ulp,
            1.0 - 2.0 * ulp,
            ulp,
            2.0 * ulp,
            0.5,
            FRAC_1_SQRT_2,
        ];
        u1s.extend([FRAC_1_SQRT_2 - ulp, FRAC_1_SQRT_2 + ulp, 0.5 - ulp / 2.0, 1e-10]);
        let mut u2s = vec![0.0, ulp, 1.0 - ulp, 0.5, 0.25, 0.75];
        // The octants' edges in [0, 1), where the nearest quarter turn changes.
        for k in 0..4 {
            let edge = (2 * k + 1) as f64 / 8.0;
            u2s.extend([edge - ulp, edge, edge + ulp]);
        }
        let pairs: Vec<(f64, f64)> = u1s
            .iter()
            .flat_map(|&a| u2s.iter().map(move |&b| (a, b)))
            .collect();
        let measured = worst(&pairs);
        assert!(measured < RELATIVE_BOUND / 1000.0, "{measured:e}");
    }

    #[test]
    fn a_block_is_its_pairs() {
        let pairs = uniforms(BLOCK, 2);
        let u1: [f64; BLOCK] = std::array::from_fn(|i| pairs[i].0);
        let u2: [f64; BLOCK] = std::array::from_fn(|i| pairs[i].1);
        let [a, b, r] = approx_block(&u1, &u2);
        for i in 0..BLOCK {
            let (x, y, s) = approx(u1[i], u2[i]);
            assert_eq!(
                (a[i].to_bits(), b[i].to_bits(), r[i].to_bits()),
                (x.to_bits(), y.to_bits(), s.to_bits())
            );
        }
    }

    #[test]
    fn the_two_parts_of_a_quarter_turn_are_a_quarter_turn() {
        // π/2 - FRAC_PI_2 = 6.123233995736766e-17 (FRAC_PI_2 is rounded).
        let tail = (PIO2_HI - std::f64::consts::FRAC_PI_2) + PIO2_LO;
        assert!((tail - 6.123_233_995_736_766e-17).abs() < 1e-25, "{tail:e}");
        // k · PIO2_HI is exact for k ≤ 4: its low 20 bits are zero.
        assert_eq!(PIO2_HI.to_bits() & 0xf_ffff, 0);
    }
}
