//! `info`, `simulate`, `drop-test` and `capture-test`: the model and short
//! physics runs.

use super::args::{BallArg, JsonArg, LayoutArg, parse_seconds};
use crate::harness::capture_test::{self, CaptureReport, Entry};
use crate::harness::demo;
use crate::harness::drop_test::{self, DEFAULT_HEIGHT_M, Surface};
use crate::harness::info::ModelInfo;
use crate::layout::Layout;
use crate::mujoco::Model;
use crate::plant::mjcf::{self, MjcfSource};
use crate::plant::world_model;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// MJCF file (default: the stock scene for --ball).
    #[arg(long)]
    model: Option<PathBuf>,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    output: JsonArg,
}

pub fn info(a: InfoArgs) -> anyhow::Result<()> {
    let (info, path) = match a.model {
        Some(path) => (ModelInfo::of(&Model::from_xml(&path)?), path),
        None => {
            let model = world_model(a.ball.ball, Layout::default())?;
            let label = MjcfSource::current().label(a.ball.ball.scene_file());
            (ModelInfo::of(&model), label)
        }
    };
    a.output.print_pretty(&info, || info.to_text(&path))
}

#[derive(Debug, Args)]
pub struct ExportMjcfArgs {
    /// Directory to write the files into (made if missing).
    dir: PathBuf,
    /// Replace files there that differ from the built-in ones (an edited
    /// scene); without it such a file is an error and nothing is written.
    #[arg(long)]
    force: bool,
}

pub fn export_mjcf(a: ExportMjcfArgs) -> anyhow::Result<()> {
    let written = mjcf::export(&a.dir, a.force)?;
    println!(
        "wrote {} files to {} (open {} in mujoco-simulate; --mjcf-dir {} loads them)",
        written.len(),
        a.dir.display(),
        a.dir.join("scene.xml").display(),
        a.dir.display()
    );
    Ok(())
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    ball: BallArg,
    /// Simulated seconds (0 < T <= 600).
    #[arg(long, default_value_t = 2.0, value_parser = parse_seconds)]
    seconds: f64,
    #[command(flatten)]
    output: JsonArg,
}

pub fn simulate(a: SimulateArgs) -> anyhow::Result<()> {
    let report = demo::simulate(a.ball.ball, a.seconds)?;
    a.output.print_pretty(&report, || report.to_text())
}

#[derive(Debug, Args)]
pub struct DropTestArgs {
    #[command(flatten)]
    ball: BallArg,
    /// What the ball falls on.
    #[arg(long, value_enum, default_value_t = Surface::Table)]
    surface: Surface,
    /// Drop height in metres, ball bottom above the surface (0 < H <= 5).
    #[arg(long, default_value_t = DEFAULT_HEIGHT_M, allow_negative_numbers = true)]
    height: f64,
    #[command(flatten)]
    output: JsonArg,
}

pub fn drop_test(a: DropTestArgs) -> anyhow::Result<()> {
    let report = drop_test::drop_test(a.ball.ball, a.surface, a.height)?;
    a.output.print(&report, || format!("{report}\n"))
}

#[derive(Debug, Args)]
pub struct CaptureTestArgs {
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    /// The cup the ball is sent to (the world's numbering).
    #[arg(long, default_value_t = 0)]
    cup: usize,
    /// The ball's speed as it comes down through the rims' height, m/s.
    #[arg(long, default_value_t = 4.5, allow_negative_numbers = true)]
    speed: f64,
    /// Its path's angle below the horizontal there, degrees.
    #[arg(long, default_value_t = 47.0, allow_negative_numbers = true)]
    descent: f64,
    /// Its topspin, rad/s about the throw's left axis (negative: backspin).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    topspin: f64,
    /// The crossings' offset to the left of the rim's centre, m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    across: f64,
    /// The first crossing, m along the throw from the rim's centre.
    #[arg(long, default_value_t = -0.04, allow_negative_numbers = true)]
    from: f64,
    /// The last crossing, m.
    #[arg(long, default_value_t = 0.06, allow_negative_numbers = true)]
    to: f64,
    /// Between crossings, m.
    #[arg(long, default_value_t = 0.002, allow_negative_numbers = true)]
    step: f64,
    #[command(flatten)]
    output: JsonArg,
}

/// The scan and its window, as `capture-test --json` prints them.
#[derive(Debug, serde::Serialize)]
struct CaptureScan {
    shots: Vec<CaptureReport>,
    window_m: Option<(f64, f64)>,
}

pub fn capture_test(a: CaptureTestArgs) -> anyhow::Result<()> {
    let along = capture_test::crossings(a.from, a.to, a.step)?;
    let mut scene = crate::plant::Scene::load_layout(a.ball.ball, a.layout.get())?;
    let entry = Entry {
        speed: a.speed,
        descent_deg: a.descent,
        topspin_rad_s: a.topspin,
    };
    let shots = capture_test::scan(&mut scene, a.cup, entry, &along, a.across)?;
    let scan = CaptureScan {
        window_m: capture_test::window(&shots),
        shots,
    };
    a.output.print_pretty(&scan, || capture_text(&scan))
}

fn capture_text(scan: &CaptureScan) -> String {
    let mut s = String::new();
    for r in &scan.shots {
        let crossed = r
            .crossed_m
            .map_or("touched first".into(), |c| format!("{:+.1} mm", c[0] * 1e3));
        let touch = if r.touched_rim { "touched the rim" } else { "clean" };
        let rest = if r.captured { "in" } else { "out" };
        s += &format!(
            "{:+6.1} mm (crossed {crossed}): {touch}, {rest}\n",
            r.along_m * 1e3
        );
    }
    s += &match scan.window_m {
        Some((a, b)) => format!("window: {:+.1} to {:+.1} mm along the throw\n", a * 1e3, b * 1e3),
        None => "window: none captured\n".into(),
    };
    s
}
