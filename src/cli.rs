//! Command-line interface (`clap`): parses arguments, runs a command, prints
//! a one-line error and exits non-zero on failure.

use crate::demo;
use crate::info::ModelInfo;
use crate::mujoco::{CameraId, Model, Renderer};
use crate::perception::{self, detect_report};
use crate::pick::{self, PickConfig};
use crate::placement::{self, PlacementConfig};
use crate::play;
use crate::scene::{BallKind, Scene};
use crate::sweep;
use crate::throw::Planner;
use crate::video::Recorder;
use crate::vision::{self, DetectorConfig};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "beerpong",
    version,
    about = "A UR3 arm with a Jaco hand playing beer pong in MuJoCo"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Describe a model: bodies, joints and their limits, actuators, cameras, equalities.
    Info {
        /// MJCF file (default: the stock scene for --ball).
        #[arg(long)]
        model: Option<PathBuf>,
        /// Ball variant of the stock scene.
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// A short physics run: one ball dropped into a cup, one rolled along the
    /// table, the arm holding still; prints where everything ended up.
    Simulate {
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        /// Simulated seconds (0 < T <= 600).
        #[arg(long, default_value_t = 2.0, value_parser = parse_seconds)]
        seconds: f64,
        #[arg(long)]
        json: bool,
    },
    /// Render the scene from a camera to a PNG, after placing the balls for a seed.
    Render {
        /// Camera name (`overhead`, `broadcast`, ...).
        #[arg(long, default_value = "overhead")]
        camera: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=8192))]
        width: u32,
        #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=8192))]
        height: u32,
        /// Output PNG.
        #[arg(long)]
        out: PathBuf,
        /// Also write the depth image (16-bit PNG, millimetres).
        #[arg(long)]
        depth: Option<PathBuf>,
    },
    /// Place the balls for a seed, find them in the overhead image, and
    /// compare with the simulator's ground truth.
    Detect {
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=8192))]
        width: u32,
        #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=8192))]
        height: u32,
        /// Write the image with each detected ball circled.
        #[arg(long)]
        annotate: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Detect a ball, reach it, grasp it, lift it.
    Pick {
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        /// MP4 of the broadcast camera (30 frames per simulated second).
        #[arg(long)]
        video: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// One full episode: detect, pick, throw into a cup, score.
    Play {
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Target cup 0..5 (0 = apex; default: seed mod 6).
        #[arg(long, value_parser = clap::value_parser!(u64).range(0..6))]
        target: Option<u64>,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long, value_enum, default_value_t = Planner::Model)]
        planner: Planner,
        /// MP4 of the broadcast camera (30 frames per simulated second).
        #[arg(long)]
        video: Option<PathBuf>,
        /// Also write each video frame as PNG into this directory.
        #[arg(long)]
        frames: Option<PathBuf>,
        /// PNG with side and top views of the planned and actual ball path.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// CSV of the ball's state (ground truth) from release to rest:
        /// t,x,y,z,vx,vy,vz, then wx,wy,wz (spin).
        #[arg(long)]
        trajectory: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Many episodes in parallel, with a summary: hit rate overall and per cup.
    Sweep {
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
        episodes: u64,
        /// Worker threads (one simulation each).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=256))]
        jobs: u64,
        #[arg(long, default_value_t = 0)]
        seed_base: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long, value_enum, default_value_t = Planner::Model)]
        planner: Planner,
        /// Run only the I-th of N disjoint slices (1-based), e.g. 2/8.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// JSON lines, one per episode.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Merge the JSON lines of sweeps (e.g. all shards) into one summary.
    Summarize {
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Pick success over many seeds.
    PickEval {
        #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        seeds: u64,
        #[arg(long, default_value_t = 0)]
        seed_base: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long)]
        json: bool,
    },
    /// Detector accuracy over many seeds: found, false positives, error percentiles.
    DetectEval {
        /// Number of seeds.
        #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        seeds: u64,
        /// First seed.
        #[arg(long, default_value_t = 0)]
        seed_base: u64,
        #[arg(long, value_enum, default_value_t = BallKind::Seed)]
        ball: BallKind,
        #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=8192))]
        width: u32,
        #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=8192))]
        height: u32,
        /// Save each frame as PNG plus `truth.jsonl` here (for benches/).
        #[arg(long)]
        frames: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}` is not I/N"))?;
    let (i, n): (usize, usize) = (
        i.parse().map_err(|_| format!("bad I in `{s}`"))?,
        n.parse().map_err(|_| format!("bad N in `{s}`"))?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(format!("shard {i}/{n}: need 1 <= I <= N"));
    }
    Ok((i, n))
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() && v > 0.0 && v <= 600.0 {
        Ok(v)
    } else {
        Err(format!("{v} is outside 0 < seconds <= 600"))
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn"))
        .format_timestamp(None)
        .init();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Info { model, ball, json } => {
            let path = model.unwrap_or_else(|| ball.scene_path());
            let model = Model::from_xml(&path)?;
            let info = ModelInfo::of(&model);
            if json {
                println!("{}", serde_json::to_string_pretty(&info)?);
            } else {
                print!("{}", info.to_text(&path));
            }
        }
        Command::Simulate { ball, seconds, json } => {
            let report = demo::simulate(ball, seconds)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.to_text());
            }
        }
        Command::Render {
            camera,
            seed,
            ball,
            width,
            height,
            out,
            depth,
        } => {
            let mut scene = Scene::load(ball)?;
            placement::set_up(&mut scene, seed, &PlacementConfig::default())?;
            let cam = camera_by_name(scene.sim.model(), &camera)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let (rgb, d) = renderer.render(&scene.sim, cam, width, height, depth.is_some())?;
            save_png(&rgb, &out)?;
            if let (Some(path), Some(d)) = (depth, d) {
                let mm = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(width, height, |x, y| {
                    image::Luma([(d.get_pixel(x, y)[0] * 1000.0).clamp(0.0, 65535.0) as u16])
                });
                mm.save(&path)
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
            }
            eprintln!(
                "rendered {width}x{height} from `{camera}` with {}",
                renderer.gl_description()
            );
        }
        Command::Pick {
            seed,
            ball,
            video,
            json,
        } => {
            let mut scene = Scene::load(ball)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let recorder = video
                .as_deref()
                .map(|p| Recorder::new(&scene, scene.ids.broadcast, (640, 480), 30, Some(p), None))
                .transpose()?;
            let r = pick::run_pick(&mut scene, &mut renderer, seed, &PickConfig::default(), recorder)?;
            if json {
                println!("{}", serde_json::to_string(&r)?);
            } else {
                println!(
                    "seed {}: ball at ({:.4}, {:.4}) detected at ({:.4}, {:.4}); grasped {}, lifted {:.3} m, grip error {:.2} mm, peak speed {:.0} % of limit, peak tracking error {:.4} rad, {:.2} s simulated in {:.2} s",
                    r.seed,
                    r.ball_true[0],
                    r.ball_true[1],
                    r.ball_detected[0],
                    r.ball_detected[1],
                    r.grasped,
                    r.lift_m,
                    r.ee_error_mm,
                    100.0 * r.peak_joint_speed_frac.iter().cloned().fold(0.0, f64::max),
                    r.peak_tracking_error_rad,
                    r.sim_time_s,
                    r.wall_time_s
                );
            }
        }
        Command::Play {
            seed,
            target,
            ball,
            planner,
            video,
            frames,
            plot,
            trajectory,
            json,
        } => {
            let mut scene = Scene::load(ball)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let recorder = if video.is_some() || frames.is_some() {
                Some(Recorder::new(
                    &scene,
                    scene.ids.broadcast,
                    (640, 480),
                    30,
                    video.as_deref(),
                    frames.as_deref(),
                )?)
            } else {
                None
            };
            let target = target.map_or_else(|| play::default_target(seed), |t| t as usize);
            let r = play::play(&mut scene, &mut renderer, seed, target, planner, recorder)?;
            if let Some(path) = trajectory {
                play::write_trajectory_csv(&path, &r.trajectory)?;
            }
            if let Some(path) = plot {
                let cups: Vec<_> = scene
                    .ids
                    .cups
                    .iter()
                    .map(|c| (scene.sim.site_pose(c.rim).translation.vector, 0.04))
                    .collect();
                crate::plot::throw_plot(&path, &r.planned_path, &r.trajectory, &cups, r.target)?;
            }
            if json {
                println!("{}", serde_json::to_string(&r)?);
            } else {
                let landed = r.landed_cup.map_or("no cup".to_owned(), |k| format!("cup {k}"));
                println!(
                    "seed {} ({:?} ball, {:?} planner): target cup {}, {} ({landed}), miss {:.1} mm; released at t = {:.3} s at {:.2} m/s; peak joint speed {:.0} % of its limit; {:.2} s simulated in {:.2} s",
                    r.seed,
                    r.ball,
                    r.planner,
                    r.target,
                    if r.hit { "HIT" } else { "miss" },
                    r.miss_m * 1e3,
                    r.release.t,
                    nalgebra::Vector3::from(r.release.vel).norm(),
                    100.0 * r.peak_joint_speed_frac.iter().cloned().fold(0.0, f64::max),
                    r.sim_time_s,
                    r.wall_time_s
                );
            }
        }
        Command::Sweep {
            episodes,
            jobs,
            seed_base,
            ball,
            planner,
            shard,
            out,
            json,
        } => {
            let indices = match shard {
                Some(sh) => sweep::shard_indices(episodes as usize, sh)?,
                None => (0..episodes as usize).collect(),
            };
            let bar = indicatif::ProgressBar::new(indices.len() as u64);
            let file = out
                .as_ref()
                .map(|p| {
                    std::fs::File::create(p)
                        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", p.display()))
                })
                .transpose()?
                .map(std::sync::Mutex::new);
            let on_done = |line: &sweep::EpisodeLine| {
                if let Some(f) = &file {
                    use std::io::Write;
                    let mut f = f.lock().unwrap_or_else(|p| p.into_inner());
                    if let Ok(text) = serde_json::to_string(line) {
                        let _ = writeln!(f, "{text}");
                    }
                }
                bar.inc(1);
            };
            let lines = sweep::run(ball, planner, seed_base, &indices, jobs as usize, &on_done)?;
            bar.finish_and_clear();
            let summary = sweep::Summary::of(&lines);
            if json {
                println!("{}", serde_json::to_string(&summary)?);
            } else {
                print!("{}", summary.to_text());
            }
        }
        Command::Summarize { files, json } => {
            let mut lines = Vec::new();
            for f in &files {
                let text = std::fs::read_to_string(f)
                    .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", f.display()))?;
                for (n, l) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
                    let line: sweep::EpisodeLine = serde_json::from_str(l).map_err(|e| {
                        anyhow::anyhow!("{}:{}: not an episode line: {e}", f.display(), n + 1)
                    })?;
                    lines.push(line);
                }
            }
            let summary = sweep::Summary::of(&lines);
            if json {
                println!("{}", serde_json::to_string(&summary)?);
            } else {
                print!("{}", summary.to_text());
            }
        }
        Command::PickEval {
            seeds,
            seed_base,
            ball,
            json,
        } => {
            let mut scene = Scene::load(ball)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let bar = indicatif::ProgressBar::new(seeds);
            let (mut ok, mut failures) = (0u64, Vec::new());
            let (mut worst_speed, mut worst_err, mut worst_ee) = (0.0f64, 0.0f64, 0.0f64);
            for seed in seed_base..seed_base + seeds {
                match pick::run_pick(&mut scene, &mut renderer, seed, &PickConfig::default(), None) {
                    Ok(r) => {
                        if r.grasped {
                            ok += 1;
                        } else {
                            failures.push(format!("seed {seed}: not grasped (lift {:.3} m)", r.lift_m));
                        }
                        worst_speed =
                            worst_speed.max(r.peak_joint_speed_frac.iter().cloned().fold(0.0, f64::max));
                        worst_err = worst_err.max(r.peak_tracking_error_rad);
                        worst_ee = worst_ee.max(r.ee_error_mm);
                    }
                    Err(e) => failures.push(format!("seed {seed}: {e}")),
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            let summary = serde_json::json!({
                "ball": ball, "seeds": seeds, "grasped": ok, "success_rate": ok as f64 / seeds as f64,
                "worst_peak_speed_frac": worst_speed, "worst_tracking_error_rad": worst_err,
                "worst_ee_error_mm": worst_ee, "failures": failures,
            });
            if json {
                println!("{summary}");
            } else {
                println!(
                    "{ball:?} ball: {ok}/{seeds} picks grasped ({:.1} %); worst peak joint speed {:.0} % of its limit, worst tracking error {worst_err:.4} rad, worst grip error {worst_ee:.2} mm",
                    100.0 * ok as f64 / seeds as f64,
                    100.0 * worst_speed
                );
                for f in &failures {
                    println!("  {f}");
                }
            }
        }
        Command::DetectEval {
            seeds,
            seed_base,
            ball,
            width,
            height,
            frames,
            json,
        } => {
            let mut scene = Scene::load(ball)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let cfg = DetectorConfig::default();
            let mut truth_lines = String::new();
            if let Some(dir) = &frames {
                std::fs::create_dir_all(dir)
                    .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
            }
            let bar = indicatif::ProgressBar::new(seeds);
            let mut reports = Vec::new();
            for seed in seed_base..seed_base + seeds {
                let (report, frame, _) = detect_report(&mut scene, &mut renderer, seed, width, height, &cfg)?;
                if let Some(dir) = &frames {
                    let file = format!("{:?}_{width}x{height}_{seed:06}.png", ball).to_lowercase();
                    save_png(&frame.image, &dir.join(&file))?;
                    let truth = perception::frame_truth(&scene, &frame, file, seed);
                    truth_lines.push_str(&serde_json::to_string(&truth)?);
                    truth_lines.push('\n');
                }
                reports.push(report);
                bar.inc(1);
            }
            bar.finish_and_clear();
            if let Some(dir) = &frames {
                let path = dir.join("truth.jsonl");
                std::fs::write(&path, truth_lines)
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
            }
            let s = perception::DetectSummary::from_reports(ball, &reports);
            if json {
                println!("{}", serde_json::to_string(&s)?);
            } else {
                println!(
                    "{:?} ball, {}x{}, {} seeds: {}/{} balls found, {} false positives, error median {:.3} mm, p95 {:.3} mm, worst {:.3} mm; render {:.1} ms, detect {:.2} ms per frame",
                    s.ball,
                    s.width,
                    s.height,
                    s.seeds,
                    s.found,
                    s.balls,
                    s.false_positives,
                    s.median_error_mm,
                    s.p95_error_mm,
                    s.worst_error_mm,
                    s.mean_render_ms,
                    s.mean_detect_ms
                );
            }
        }
        Command::Detect {
            seed,
            ball,
            width,
            height,
            annotate,
            json,
        } => {
            let mut scene = Scene::load(ball)?;
            let mut renderer = Renderer::new(scene.sim.model())?;
            let cfg = DetectorConfig::default();
            let (report, frame, dets) = detect_report(&mut scene, &mut renderer, seed, width, height, &cfg)?;
            if let Some(path) = annotate {
                save_png(&vision::annotate(&frame.image, &dets), &path)?;
            }
            if json {
                println!("{}", serde_json::to_string(&report)?);
            } else {
                for (i, b) in report.balls.iter().enumerate() {
                    let t = b.truth;
                    match (b.detected, b.error_mm) {
                        (Some(d), Some(e)) => println!(
                            "ball {i}: true ({:.4}, {:.4}, {:.4}) detected ({:.4}, {:.4}, {:.4}) error {e:.3} mm",
                            t[0], t[1], t[2], d[0], d[1], d[2]
                        ),
                        _ => println!("ball {i}: true ({:.4}, {:.4}, {:.4}) not found", t[0], t[1], t[2]),
                    }
                }
                println!(
                    "false positives {}, render {:.1} ms, detect {:.2} ms",
                    report.false_positives, report.render_ms, report.detect_ms
                );
            }
        }
    }
    Ok(())
}

/// Looks a camera up; an unknown name lists the cameras there are.
fn camera_by_name(model: &Model, name: &str) -> anyhow::Result<CameraId> {
    model.camera(name).map_err(|_| {
        let names: Vec<_> = model.cameras().filter_map(|c| model.name(c)).collect();
        anyhow::anyhow!("no camera named `{name}`; cameras: {}", names.join(", "))
    })
}

fn save_png(img: &image::RgbImage, path: &std::path::Path) -> anyhow::Result<()> {
    img.save(path)
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}
