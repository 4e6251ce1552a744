//! Argument groups that several commands share (`#[command(flatten)]`),
//! the one validator of each kind of value, and the up-front check that
//! every output can be written.

use crate::harness::video::Recorder;
use crate::layout::{Layout, Rack, Table};
use crate::plant::{BallKind, Scene};
use crate::world::World;
use crate::world::rerack::Reracks;
use crate::world::uncertainty::WorldSpec;
use anyhow::Context;
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// `--ball`.
#[derive(Debug, Args)]
pub struct BallArg {
    /// Ball variant (and the stock scene made for it).
    #[arg(long, value_enum, default_value_t = BallKind::Seed)]
    pub ball: BallKind,
}

impl BallArg {
    /// The stock world for the ball, in `spec`, with its overhead camera.
    pub fn world(&self, spec: &WorldSpec) -> anyhow::Result<World> {
        self.world_on(Layout::default(), spec)
    }

    /// The world for the ball on `layout`, in `spec`, with its overhead camera.
    pub fn world_on(&self, layout: Layout, spec: &WorldSpec) -> anyhow::Result<World> {
        Ok(World::load_layout(self.ball, layout, spec.clone())?.with_camera()?)
    }
}

/// `--table` and `--rack`.
#[derive(Debug, Clone, Copy, Args)]
pub struct LayoutArg {
    /// The table: `seed` (1.83 x 0.89 m, 80 mm cups) or `regulation`
    /// (2.44 x 0.61 m, 16 oz cups).
    #[arg(long, value_enum, default_value_t = Table::Seed)]
    pub table: Table,
    /// The rack: `six` (3-2-1), `ten` (4-3-2-1, rims touching) or `random`
    /// (six cups at seeded spots on the far half).
    #[arg(long, value_enum, default_value_t = Rack::Six)]
    pub rack: Rack,
}

impl LayoutArg {
    pub fn get(&self) -> Layout {
        Layout::new(self.table, self.rack)
    }
}

/// A command line that parsed but does not make sense (a cup the rack does
/// not have): reported like clap's own errors, with exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Usage(pub String);

/// `--mjcf-dir`: an existing directory.
pub fn parse_dir(s: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(s);
    if path.is_dir() {
        Ok(path)
    } else {
        Err(format!("{s} is not a directory"))
    }
}

/// `--json`, and printing a report as JSON or text.
/// `--world nominal|realistic|FILE.toml`: the world's parameters, drawn per
/// episode from the seed (see `mjcf/realistic.toml`).
#[derive(Debug, Clone, Args)]
pub struct WorldArg {
    /// The world: `nominal` (as modelled), `realistic` (drawn per seed from
    /// the scene tree's realistic.toml) or a TOML file of the same shape.
    #[arg(long, default_value = "nominal", value_parser = parse_world)]
    pub world: WorldSpec,
}

fn parse_world(s: &str) -> Result<WorldSpec, String> {
    WorldSpec::parse(s).map_err(|e| e.to_string())
}

#[derive(Debug, Args)]
pub struct JsonArg {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl JsonArg {
    /// Prints `value` as one line of JSON, or `text()`.
    pub fn print<T: Serialize>(&self, value: &T, text: impl FnOnce() -> String) -> anyhow::Result<()> {
        self.emit(|| serde_json::to_string(value), text)
    }

    /// Prints `value` as indented JSON, or `text()`.
    pub fn print_pretty<T: Serialize>(&self, value: &T, text: impl FnOnce() -> String) -> anyhow::Result<()> {
        self.emit(|| serde_json::to_string_pretty(value), text)
    }

    fn emit(
        &self,
        json: impl FnOnce() -> serde_json::Result<String>,
        text: impl FnOnce() -> String,
    ) -> anyhow::Result<()> {
        if self.json {
            println!("{}", json()?);
        } else {
            print!("{}", text());
        }
        Ok(())
    }
}

/// `--width`, `--height` of a rendered image.
#[derive(Debug, Args)]
pub struct ImageSize {
    /// Image width (pixels).
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=8192))]
    pub width: u32,
    /// Image height (pixels).
    #[arg(long, default_value_t = 480, value_parser = clap::value_parser!(u32).range(1..=8192))]
    pub height: u32,
}

impl ImageSize {
    pub fn get(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

/// `--seed` of one episode.
#[derive(Debug, Args)]
pub struct SeedArg {
    /// Seed of the ball placement (and of the episode).
    #[arg(long, default_value_t = 0, value_parser = parse_seed, allow_negative_numbers = true)]
    pub seed: u64,
}

/// `--seed-base`: the first seed of many.
#[derive(Debug, Args)]
pub struct SeedBase {
    /// First seed.
    #[arg(long, default_value_t = 0, value_parser = parse_seed, allow_negative_numbers = true)]
    pub seed_base: u64,
}

/// `--seeds`, `--seed-base` of an evaluation: a group per default number of
/// seeds (a generic `Seeds<N>` would not do: clap keeps one default string
/// for all its instances).
macro_rules! seeds_group {
    ($name:ident, $default:literal) => {
        #[derive(Debug, Args)]
        pub struct $name {
            /// Number of seeds.
            #[arg(long, default_value_t = $default, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
            pub seeds: u64,
            #[command(flatten)]
            pub base: SeedBase,
        }

        impl $name {
            pub fn range(&self) -> std::ops::Range<u64> {
                self.base.seed_base..self.base.seed_base.saturating_add(self.seeds)
            }
        }
    };
}

seeds_group!(PickSeeds, 300);
seeds_group!(DetectSeeds, 500);

/// `--video`: an MP4 of the broadcast camera.
#[derive(Debug, Args)]
pub struct VideoArg {
    /// MP4 of the broadcast camera (30 frames per simulated second).
    #[arg(long)]
    pub video: Option<PathBuf>,
}

impl VideoArg {
    /// A 640x480, 30 fps recorder of the broadcast camera into the video
    /// and/or PNGs in `frames`; none if neither is wanted.
    pub fn recorder(&self, scene: &Scene, frames: Option<&Path>) -> anyhow::Result<Option<Recorder>> {
        let video = self.video.as_deref();
        if video.is_none() && frames.is_none() {
            return Ok(None);
        }
        let camera = scene.ids.broadcast;
        Ok(Some(Recorder::new(scene, camera, (640, 480), 30, video, frames)?))
    }
}

/// A seed: a whole number from 0 to 2^64 - 1.
pub fn parse_seed(s: &str) -> Result<u64, String> {
    s.parse()
        .map_err(|_| format!("seed must be a non-negative integer, got {s}"))
}

/// A target cup checked by the library's one check against the rack.
pub fn check_target(cup: usize, layout: Layout) -> anyhow::Result<usize> {
    crate::plant::check_cup(cup, layout.cup_count()).map_err(|e| Usage(e.to_string()).into())
}

/// `--rerack 6,3` of a game.
#[derive(Debug, Args)]
pub struct RerackArg {
    /// Re-rack the cups left into the rules' compact formation when this
    /// many are left (a comma list, e.g. 6,3; formations for 1, 2, 3, 4
    /// and 6 cups). The robot is not told: it sees the rack change.
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', value_parser = parse_rerack_count)]
    pub rerack: Vec<usize>,
}

impl RerackArg {
    pub fn get(&self, layout: Layout) -> anyhow::Result<Reracks> {
        check_reracks(&self.rerack, layout)
    }
}

/// A count of cups left to re-rack at (checked against the rack once it is
/// known: [`check_reracks`]).
pub fn parse_rerack_count(s: &str) -> Result<usize, String> {
    match s.trim().parse() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "a re-rack is at a count of cups left, a whole number from 1, got `{s}`"
        )),
    }
}

/// Re-rack counts checked by the library's one check against the rack.
pub fn check_reracks(counts: &[usize], layout: Layout) -> anyhow::Result<Reracks> {
    Reracks::new(counts, layout.cup_count()).map_err(|e| Usage(e.to_string()).into())
}

/// Simulated seconds: 0 < T <= 600.
pub fn parse_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() && v > 0.0 && v <= 600.0 {
        Ok(v)
    } else {
        Err(format!("{v} is outside 0 < seconds <= 600"))
    }
}

/// Fails at once, before any work, if an output could not be written when
/// the work is done: each file's folder must exist and take a new file (an
/// existing file must be writable); each folder of `dirs` is created and
/// must take a new file. The error names the path and the reason.
pub fn check_outputs(files: &[Option<&Path>], dirs: &[Option<&Path>]) -> anyhow::Result<()> {
    let checks = files.iter().flatten().map(|p| (p, check_file(p)));
    let checks = checks.chain(dirs.iter().flatten().map(|d| (d, check_dir(d))));
    for (path, check) in checks {
        check
            .map_err(|source| crate::Error::Io {
                path: path.to_path_buf(),
                source,
            })
            .context("cannot write output")?;
    }
    Ok(())
}

fn check_file(path: &Path) -> std::io::Result<()> {
    let mut open = std::fs::OpenOptions::new();
    if path.exists() {
        // Appending opens it for writing without changing it.
        open.append(true).open(path).map(drop)
    } else {
        open.write(true).create_new(true).open(path)?;
        std::fs::remove_file(path)
    }
}

fn check_dir(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    check_file(&dir.join(format!(".beerpong-{}.probe", std::process::id())))
}

/// Runs `work` with a progress bar of `n` steps; `work` ticks it.
pub fn with_progress<T>(n: u64, work: impl FnOnce(&mut dyn FnMut(u64)) -> T) -> T {
    let bar = indicatif::ProgressBar::new(n);
    let out = work(&mut |_| bar.inc(1));
    bar.finish_and_clear();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_and_cups_say_what_is_wrong() {
        assert_eq!(parse_seed("42"), Ok(42));
        assert_eq!(
            parse_seed("-1").unwrap_err(),
            "seed must be a non-negative integer, got -1"
        );
        let err = check_target(6, Layout::default()).unwrap_err();
        assert!(
            err.to_string().contains("cup 6 does not exist: cups are 0..5"),
            "{err}"
        );
        assert!(err.downcast_ref::<Usage>().is_some());
        assert_eq!(check_target(9, Layout::new(Table::Seed, Rack::Ten)).unwrap(), 9);
        assert_eq!(parse_rerack_count("3"), Ok(3));
        for bad in ["0", "-1", "abc", "", "2.5"] {
            assert!(parse_rerack_count(bad).is_err(), "{bad}");
        }
        let six = Layout::default();
        assert_eq!(check_reracks(&[3, 4], six).unwrap().counts(), [4, 3]);
        for bad in [&[6, 3][..], &[3, 3], &[5], &[10]] {
            let err = check_reracks(bad, six).unwrap_err();
            assert!(err.downcast_ref::<Usage>().is_some(), "{bad:?}: {err}");
        }
        let ten = Layout::new(Table::Seed, Rack::Ten);
        assert_eq!(check_reracks(&[6, 3], ten).unwrap().counts(), [6, 3]);
        assert_eq!(parse_seconds("2.5"), Ok(2.5));
        for bad in ["0", "-3", "nan", "601", "x"] {
            assert!(parse_seconds(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn outputs_are_checked_up_front_and_left_as_they_were() {
        let dir = tempfile::tempdir().unwrap();
        let new = dir.path().join("new.png");
        let old = dir.path().join("old.csv");
        std::fs::write(&old, "kept").unwrap();
        let frames = dir.path().join("a/b");
        check_outputs(&[Some(&new), Some(&old), None], &[Some(&frames)]).unwrap();
        assert!(!new.exists(), "the check leaves no file behind");
        assert_eq!(std::fs::read_to_string(&old).unwrap(), "kept");
        assert_eq!(std::fs::read_dir(&frames).unwrap().count(), 0);
        let bad = Path::new("/no/such/dir/x.mp4");
        let err = format!("{:#}", check_outputs(&[Some(bad)], &[]).unwrap_err());
        assert!(
            err.contains("/no/such/dir/x.mp4") && err.contains("No such file"),
            "{err}"
        );
        let err = format!("{:#}", check_outputs(&[Some(dir.path())], &[]).unwrap_err());
        assert!(err.contains("directory"), "{err}");
        let err = format!("{:#}", check_outputs(&[], &[Some(&old)]).unwrap_err());
        assert!(err.contains("old.csv"), "{err}");
    }
}
