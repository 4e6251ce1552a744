//! `info`, `simulate` and `drop-test`: the model and short physics runs.

use super::args::{BallArg, JsonArg, parse_seconds};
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
