//! Frames per second of `Renderer::render` for the overhead camera, with the
//! GL back end `MUJOCO_GL` names, and of a calibration-sized window (113 ×
//! 113 of the 1280 × 960 image, around a ball) and of the whole image, each
//! with its scene pruned for the view (`Renderer::set_pruning`) against
//! drawn as MuJoCo draws it, alternating in this process. Run by
//! `benches/render_fps.sh`, which runs EGL and OSMesa in the same script.
//!
//! Usage: cargo bench --bench render_fps -- WIDTH HEIGHT FRAMES

use beerpong::brain::vision::PinholeCamera;
use beerpong::mujoco::{GlContext, Renderer, View, Window};
use beerpong::plant::{BallKind, Scene};
use beerpong::world::placement::{self, PlacementConfig};
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let num = |i: usize, d: u32| -> anyhow::Result<u32> {
        Ok(args.get(i).map(|s| s.parse()).transpose()?.unwrap_or(d))
    };
    let (w, h, frames) = (num(0, 640)?, num(1, 480)?, num(2, 100)?);
    let mut scene = Scene::load(BallKind::Seed)?;
    placement::set_up(&mut scene, 1, &PlacementConfig::default())?;
    let gl = GlContext::new()?;
    let desc = gl.description.clone();
    let mut renderer = Renderer::with_context(scene.sim.model(), gl)?;
    renderer.render(&scene.sim, scene.ids.overhead, w, h, false)?; // warm-up
    let start = Instant::now();
    for _ in 0..frames {
        // Step between frames so each render sees a new state, as in a video.
        scene.sim.step_n(33)?;
        std::hint::black_box(renderer.render(&scene.sim, scene.ids.overhead, w, h, false)?);
    }
    let secs = start.elapsed().as_secs_f64();
    let step_secs = {
        let t = Instant::now();
        scene.sim.step_n(33 * frames as usize)?;
        t.elapsed().as_secs_f64()
    };
    println!(
        "{desc}: {w}x{h}: {:.1} frames/s (render only)",
        frames as f64 / (secs - step_secs).max(1e-9)
    );
    pruning_ms(&scene, &mut renderer, &desc, frames)
}

/// Milliseconds a calibration-sized window and the whole 640 × 480 image
/// take, pruned and not, `frames` of each, alternating.
fn pruning_ms(scene: &Scene, renderer: &mut Renderer, desc: &str, frames: u32) -> anyhow::Result<()> {
    let (w, h) = (1280, 960);
    let camera = PinholeCamera::from_model(&scene.sim, scene.ids.overhead, w, h);
    let ball = camera
        .project(&scene.true_ball_position(0))
        .ok_or_else(|| anyhow::anyhow!("ball 0 is not in view"))?;
    let window = Window::around(ball, 56.0, (w, h), 2).ok_or_else(|| anyhow::anyhow!("no window"))?;
    let view = View::Fixed(scene.ids.overhead);
    for (full, window) in [((w, h), window), ((640, 480), Window::full(640, 480))] {
        let mut secs = [0.0; 2];
        for _ in 0..frames {
            for (i, on) in [true, false].into_iter().enumerate() {
                renderer.set_pruning(on);
                let t = Instant::now();
                std::hint::black_box(renderer.render_window(&scene.sim, view, full, window, false)?);
                secs[i] += t.elapsed().as_secs_f64();
            }
        }
        let ms = secs.map(|s| 1e3 * s / f64::from(frames));
        println!(
            "{desc}: {}x{} of {}x{}: {:.2} ms pruned for the view, {:.2} ms as MuJoCo draws it ({:.2}x)",
            window.width,
            window.height,
            full.0,
            full.1,
            ms[0],
            ms[1],
            ms[1] / ms[0]
        );
    }
    Ok(())
}
