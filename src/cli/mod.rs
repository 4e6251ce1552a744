//! Command-line interface (`clap`): parses arguments, runs a command, prints
//! a one-line error and exits non-zero on failure.
//!
//! One small function per command, in the file of its topic; the argument
//! groups several commands share, their validators and the up-front check of
//! output paths are in `args`. The work itself is the library's.

mod args;
mod call;
mod game;
mod model;
mod pick;
mod play;
mod report;
mod sensitivity;
mod sweep;
mod vision;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "beerpong",
    version,
    about = "A UR3 arm with a Jaco hand playing beer pong in MuJoCo"
)]
struct Cli {
    /// Load the scene's MJCF from DIR instead of the copy built into the
    /// binary (for editing the model; `export-mjcf` writes a tree to start
    /// from). Also `BEERPONG_MJCF_DIR`; this option wins.
    #[arg(long, global = true, value_name = "DIR", value_parser = args::parse_dir)]
    mjcf_dir: Option<std::path::PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Describe a model: bodies, joints and their limits, actuators, cameras, equalities.
    Info(model::InfoArgs),
    /// Write the scene's MJCF built into the binary into DIR, so that
    /// `mujoco-simulate DIR/scene.xml` opens what the binary runs.
    ExportMjcf(model::ExportMjcfArgs),
    /// A short physics run: one ball dropped into a cup, one rolled along the
    /// table, the arm holding still; prints where everything ended up.
    Simulate(model::SimulateArgs),
    /// Drop a ball on the table, a cup's rim or the liquid in a cup; print
    /// the rebound and the apparent restitution.
    DropTest(model::DropTestArgs),
    /// Send a ball down into a cup at crossings along the throw (speed and
    /// descent at the rims' height); print which come to rest in it.
    CaptureTest(model::CaptureTestArgs),
    /// Render the scene from a camera to a PNG, after placing the balls for a seed.
    Render(vision::RenderArgs),
    /// Place the balls for a seed, find them in the overhead image, and
    /// compare with the simulator's ground truth.
    Detect(vision::DetectArgs),
    /// Detect a ball, reach it, grasp it, lift it.
    Pick(pick::PickArgs),
    /// What a call spoken in a WAV file says: the words heard, the cup
    /// they name, the confidence (offline, PocketSphinx).
    Listen(call::ListenArgs),
    /// One full episode: detect, pick, throw into a cup, score.
    Play(play::PlayArgs),
    /// A whole game: find the cups, pick, throw, watch, learn, until the rack is cleared or the throws are spent.
    Game(game::GameArgs),
    /// Many episodes in parallel, with a summary: hit rate overall and per cup.
    Sweep(sweep::SweepArgs),
    /// First-throw hit rates with 95 % Wilson intervals: the nominal world,
    /// each uncertainty source alone, all together; per ball and planner.
    Sensitivity(sensitivity::SensitivityArgs),
    /// Merge the JSON lines of sweeps (e.g. all shards) into one summary.
    Summarize(sweep::SummarizeArgs),
    /// An HTML page (index.html in --out, figures inline) of sweeps' JSON
    /// lines: landings around the targets, hit rates per cup and by throw,
    /// throws to clear; the planners side by side.
    Report(report::ReportArgs),
    /// Pick success over many seeds.
    PickEval(pick::PickEvalArgs),
    /// Detector accuracy over many seeds: found, false positives, error percentiles.
    DetectEval(vision::DetectEvalArgs),
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn"))
        .format_timestamp(None)
        .init();
    let cli = match parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            if e.downcast_ref::<args::Usage>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// The command line, with `--mjcf-dir` in force for the whole process.
fn parse() -> Result<Cli, clap::Error> {
    let cli = Cli::try_parse()?;
    match &cli.mjcf_dir {
        // `--world realistic` read its file while parsing, before the
        // directory was chosen: parse again, reading the chosen one's.
        Some(dir) => {
            crate::plant::mjcf::choose_dir(dir.clone());
            Cli::try_parse()
        }
        None => Ok(cli),
    }
}

fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Info(a) => model::info(a),
        Command::ExportMjcf(a) => model::export_mjcf(a),
        Command::Simulate(a) => model::simulate(a),
        Command::DropTest(a) => model::drop_test(a),
        Command::CaptureTest(a) => model::capture_test(a),
        Command::Render(a) => vision::render(a),
        Command::Detect(a) => vision::detect(a),
        Command::Pick(a) => pick::pick(a),
        Command::Listen(a) => call::listen(a),
        Command::Play(a) => play::play(a),
        Command::Game(a) => game::game(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Summarize(a) => sweep::summarize(a),
        Command::Report(a) => report::report(a),
        Command::Sensitivity(a) => sensitivity::sensitivity(a),
        Command::PickEval(a) => pick::pick_eval(a),
        Command::DetectEval(a) => vision::detect_eval(a),
    }
}

/// An error and its causes on one line, each cause once (an error that
/// already shows its source is not followed by it again).
fn one_line(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain().map(|c| c.to_string()) {
        if text.is_empty() {
            text = cause;
        } else if !text.contains(&cause) {
            text = format!("{text}: {cause}");
        }
    }
    text.replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    #[test]
    fn each_evaluation_has_its_own_default_number_of_seeds() {
        use clap::CommandFactory;
        let cli = Cli::command();
        for (command, default) in [("pick-eval", "300"), ("detect-eval", "500")] {
            let sub = cli.find_subcommand(command).unwrap();
            let seeds = sub.get_arguments().find(|a| a.get_id() == "seeds").unwrap();
            assert_eq!(seeds.get_default_values(), [default], "{command}");
        }
    }

    #[test]
    fn errors_print_each_cause_once() {
        let io = crate::Error::Io {
            path: "/x/y.png".into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        let e = anyhow::Error::from(io).context("cannot write output");
        assert_eq!(one_line(&e), "cannot write output: /x/y.png: entity not found");
    }
}
