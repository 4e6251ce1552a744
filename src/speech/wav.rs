//! A spoken call read from a WAV file: any rate, any channel count, integer
//! or float samples, brought to the 16 kHz mono 16-bit PocketSphinx wants.

use crate::error::{Error, Result};
use std::path::Path;

/// The rate the acoustic model was trained at.
pub const RATE: u32 = 16_000;

/// Silence added before and after the recording (ms).
const PAD_MS: u32 = 300;

/// Half the taps of the resampler's windowed-sinc kernel, per side.
const HALF_TAPS: f64 = 16.0;

/// The standard deviation of the noise floor added to a recording (in
/// 16-bit steps: −70 dB of full scale), and its generator's seed.
const FLOOR_SIGMA: f64 = 10.0;
const FLOOR_SEED: u64 = 0x5EED_F100;

/// The samples of `path` at [`RATE`], mono.
pub fn read_16k(path: &Path) -> Result<Vec<i16>> {
    let bad = |reason: String| Error::BadWav {
        path: path.to_owned(),
        reason,
    };
    let mut reader = hound::WavReader::open(path).map_err(|e| bad(e.to_string()))?;
    let spec = reader.spec();
    let samples: Vec<f32> = match spec.sample_format {
        hound::SampleFormat::Float => reader.samples::<f32>().collect::<std::result::Result<_, _>>(),
        hound::SampleFormat::Int => {
            let full = (1i64 << (spec.bits_per_sample - 1)) as f32;
            reader
                .samples::<i32>()
                .map(|s| s.map(|v| v as f32 / full))
                .collect::<std::result::Result<_, _>>()
        }
    }
    .map_err(|e| bad(e.to_string()))?;
    let mono = to_mono(&samples, spec.channels as usize);
    if mono.is_empty() {
        return Err(bad("no samples".into()));
    }
    let resampled = resample(&mono, spec.sample_rate, RATE);
    // Silence either side: the decoder's first and last frames are taken
    // for silence, and a synthetic or trimmed recording starts at its word.
    let pad = vec![0.0; PAD_MS as usize * RATE as usize / 1000];
    let padded = pad.iter().chain(&resampled).chain(&pad);
    Ok(padded.map(|v| (v.clamp(-1.0, 1.0) * 32767.0) as i16).collect())
}

/// `samples` with a faint white noise floor added (Gaussian, −70 dBFS,
/// seeded: the same samples always give the same result). The acoustic
/// model was trained on recordings that are never digitally silent; in
/// a synthetic or padded call's exact zeros its noise estimate and
/// features go astray ("front" was heard as "throw at back"). A real
/// microphone's own floor is well above this one, which changes nothing
/// there.
pub fn with_floor(samples: &[i16]) -> Vec<i16> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(FLOOR_SEED);
    samples
        .iter()
        .map(|&s| {
            // Box-Muller: a normal deviate from two uniform ones.
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
            let n = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            (s as f64 + FLOOR_SIGMA * n).round().clamp(-32768.0, 32767.0) as i16
        })
        .collect()
}

/// The channels' mean.
fn to_mono(samples: &[f32], channels: usize) -> Vec<f32> {
    samples
        .chunks_exact(channels.max(1))
        .map(|frame| frame.iter().sum::<f32>() / frame.len() as f32)
        .collect()
}

/// `x` at rate `from` resampled to rate `to`: band-limited interpolation
/// (a Hann-windowed sinc, its cut-off the lower Nyquist frequency, so that
/// downsampling does not alias).
pub fn resample(x: &[f32], from: u32, to: u32) -> Vec<f32> {
    if from == to {
        return x.to_vec();
    }
    let step = from as f64 / to as f64;
    let cutoff = (to as f64 / from as f64).min(1.0);
    let reach = HALF_TAPS / cutoff;
    let n = (x.len() as f64 / step).floor() as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 * step;
            let lo = ((t - reach).ceil().max(0.0)) as usize;
            let hi = ((t + reach).floor() as usize).min(x.len() - 1);
            let mut acc = 0.0;
            for (k, &v) in x.iter().enumerate().take(hi + 1).skip(lo) {
                let d = t - k as f64;
                let window = 0.5 + 0.5 * (std::f64::consts::PI * d / reach).cos();
                acc += v as f64 * cutoff * sinc(cutoff * d) * window;
            }
            acc as f32
        })
        .collect()
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(freq: f64, rate: u32, secs: f64) -> Vec<f32> {
        let n = (rate as f64 * secs) as usize;
        (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * freq * i as f64 / rate as f64).sin() as f32)
            .collect()
    }

    fn rms(x: &[f32]) -> f64 {
        (x.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    }

    #[test]
    fn a_tone_keeps_its_level_and_one_above_the_new_nyquist_is_removed() {
        // 1 kHz at 22.05 kHz (espeak-ng's rate) to 16 kHz: kept, and still 1 kHz.
        let y = resample(&tone(1000.0, 22_050, 0.5), 22_050, RATE);
        assert_eq!(y.len(), 8000);
        let mid = &y[1000..7000];
        assert!(
            (rms(mid) - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01,
            "{}",
            rms(mid)
        );
        let want = tone(1000.0, RATE, 0.5);
        let err: f64 = mid
            .iter()
            .zip(&want[1000..7000])
            .map(|(a, b)| (a - b).abs() as f64)
            .fold(0.0, f64::max);
        assert!(err < 0.02, "{err}");
        // 10 kHz cannot be held at 16 kHz: it must not alias in.
        let y = resample(&tone(10_000.0, 44_100, 0.5), 44_100, RATE);
        assert!(rms(&y[1000..7000]) < 0.02, "{}", rms(&y[1000..7000]));
        // Upsampling 8 kHz keeps a 1 kHz tone.
        let y = resample(&tone(1000.0, 8000, 0.5), 8000, RATE);
        assert!((rms(&y[1000..7000]) - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01);
    }

    #[test]
    fn the_floor_is_faint_seeded_and_takes_away_digital_silence() {
        let zeros = vec![0i16; 16_000];
        let a = with_floor(&zeros);
        assert_eq!(a, with_floor(&zeros));
        let rms = (a.iter().map(|&v| (v as f64).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
        assert!((rms - FLOOR_SIGMA).abs() < 0.5, "{rms}");
        assert!(a.iter().all(|v| v.unsigned_abs() < 104), "below the silence peak");
        assert!(with_floor(&[32767])[0] > 32767 - 60, "clamped, not wrapped");
    }

    #[test]
    fn stereo_is_averaged_and_bad_files_are_errors() {
        assert_eq!(to_mono(&[1.0, 0.0, 0.5, 0.5], 2), [0.5, 0.5]);
        let dir = tempfile::tempdir().unwrap();
        let junk = dir.path().join("junk.wav");
        std::fs::write(&junk, "not a wav").unwrap();
        assert!(matches!(read_16k(&junk), Err(Error::BadWav { .. })));
        assert!(matches!(
            read_16k(&dir.path().join("none.wav")),
            Err(Error::BadWav { .. })
        ));
    }
}
