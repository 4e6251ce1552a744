//! `render`, `detect` and `detect-eval`: images of the scene and the detector.

use super::args::{
    BallArg, DetectSeeds, ImageSize, JsonArg, LayoutArg, SeedArg, WorldArg, check_outputs, with_progress,
};
use crate::brain::vision::{self, DetectorConfig};
use crate::harness::evaluation::{self, FrameDump};
use crate::harness::images;
use crate::mujoco::{CameraId, Model, Renderer};
use crate::plant::Scene;
use crate::world::placement::{self, PlacementConfig};
use clap::Args;
use std::path::PathBuf;

/// The balls placed for `--seed`, in an image of `--width` x `--height`.
#[derive(Debug, Args)]
struct Shot {
    #[command(flatten)]
    seed: SeedArg,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    size: ImageSize,
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Camera name (`overhead`, `broadcast`, ...).
    #[arg(long, default_value = "overhead")]
    camera: String,
    #[command(flatten)]
    shot: Shot,
    /// Output PNG.
    #[arg(long)]
    out: PathBuf,
    /// Also write the depth image (16-bit PNG, millimetres).
    #[arg(long)]
    depth: Option<PathBuf>,
}

pub fn render(a: RenderArgs) -> anyhow::Result<()> {
    check_outputs(&[Some(&a.out), a.depth.as_deref()], &[])?;
    let mut scene = Scene::load_layout(a.shot.ball.ball, a.shot.layout.get())?;
    placement::set_up(&mut scene, a.shot.seed.seed, &PlacementConfig::default())?;
    let cam = camera_by_name(scene.sim.model(), &a.camera)?;
    let mut renderer = Renderer::new(scene.sim.model())?;
    let (w, h) = a.shot.size.get();
    let (rgb, depth) = renderer.render(&scene.sim, cam, w, h, a.depth.is_some())?;
    images::save_png(&rgb, &a.out)?;
    if let (Some(path), Some(depth)) = (&a.depth, depth) {
        images::save_depth_png_mm(&depth, path)?;
    }
    eprintln!(
        "rendered {w}x{h} from `{}` with {}",
        a.camera,
        renderer.gl_description()
    );
    Ok(())
}

/// Looks a camera up; an unknown name lists the cameras there are.
fn camera_by_name(model: &Model, name: &str) -> anyhow::Result<CameraId> {
    model.camera(name).map_err(|_| {
        let names: Vec<_> = model.cameras().filter_map(|c| model.name(c)).collect();
        anyhow::anyhow!("no camera named `{name}`; cameras: {}", names.join(", "))
    })
}

#[derive(Debug, Args)]
pub struct DetectArgs {
    #[command(flatten)]
    shot: Shot,
    #[command(flatten)]
    world: WorldArg,
    /// Write the image with each detected ball circled.
    #[arg(long)]
    annotate: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn detect(a: DetectArgs) -> anyhow::Result<()> {
    check_outputs(&[a.annotate.as_deref()], &[])?;
    let mut world = a.shot.ball.world_on(a.shot.layout.get(), &a.world.world)?;
    let (seed, (w, h)) = (a.shot.seed.seed, a.shot.size.get());
    let cfg = DetectorConfig::default();
    let (report, frame, dets) = evaluation::detect_report(&mut world, seed, w, h, &cfg)?;
    if let Some(path) = &a.annotate {
        images::save_png(&vision::annotate(&frame.image, &dets), path)?;
    }
    a.output.print(&report, || report.to_text())
}

#[derive(Debug, Args)]
pub struct DetectEvalArgs {
    #[command(flatten)]
    seeds: DetectSeeds,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    size: ImageSize,
    #[command(flatten)]
    world: WorldArg,
    /// Save each frame as PNG plus `truth.jsonl` here (for benches/).
    #[arg(long)]
    frames: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

pub fn detect_eval(a: DetectEvalArgs) -> anyhow::Result<()> {
    check_outputs(&[], &[a.frames.as_deref()])?;
    let mut world = a.ball.world(&a.world.world)?;
    let mut dump = a.frames.as_deref().map(FrameDump::create).transpose()?;
    let cfg = DetectorConfig::default();
    let summary = with_progress(a.seeds.seeds, |tick| {
        let (seeds, size) = (a.seeds.range(), a.size.get());
        evaluation::detect_eval(&mut world, seeds, size, &cfg, dump.as_mut(), tick)
    })?;
    if let Some(dump) = dump {
        dump.finish()?;
    }
    a.output.print(&summary, || summary.to_text())
}
