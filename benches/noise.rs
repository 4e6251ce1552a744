//! The camera's image noise (`world::camera_noise::degrade`, approximate
//! Box–Muller pairs with libm's exact ones where a level could round
//! differently) against libm's pair for every two channels
//! (`degrade_with_libm`), on the same 640 × 480 image and stream, rounds
//! alternating in one process. Checks that the levels are the same.
//!
//! Usage: cargo bench --bench noise -- [ROUNDS]

use beerpong::world::camera_noise::{degrade, degrade_with_libm};
use beerpong::world::sensor_noise::{IMAGE_STREAM, episode_rng};
use std::time::Instant;

/// Milliseconds `f` takes on a fresh copy of `image`, averaged over 10 runs,
/// and its last result.
fn time_ms(image: &image::RgbImage, f: impl Fn(&mut image::RgbImage)) -> (f64, image::RgbImage) {
    let mut out = image.clone();
    let start = Instant::now();
    for _ in 0..10 {
        out = image.clone();
        f(&mut out);
    }
    (start.elapsed().as_secs_f64() * 1e3 / 10.0, out)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let rounds: usize = args.first().map(|s| s.parse()).transpose()?.unwrap_or(5);
    let image = image::RgbImage::from_fn(640, 480, |x, y| {
        image::Rgb([(x % 256) as u8, (y % 256) as u8, 128])
    });
    // A drawn world's noise and brightness (mjcf/realistic.toml's ranges).
    let (sigma, brightness) = (1.7, 1.12);
    let mut ratios = Vec::new();
    for round in 1..=rounds {
        let (fast, a) = time_ms(&image, |i| {
            degrade(i, sigma, brightness, &mut episode_rng(1, IMAGE_STREAM))
        });
        let (libm, b) = time_ms(&image, |i| {
            degrade_with_libm(i, sigma, brightness, &mut episode_rng(1, IMAGE_STREAM))
        });
        anyhow::ensure!(a == b, "the levels differ from libm's");
        println!(
            "round {round}: degrade {fast:.2} ms, libm's pairs {libm:.2} ms, {:.2}x",
            libm / fast
        );
        ratios.push(libm / fast);
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "640x480 image noise: median {:.2}x faster than libm's pairs over {rounds} rounds, the same levels",
        ratios[rounds / 2]
    );
    Ok(())
}
