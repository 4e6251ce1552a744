//! `sweep` and `summarize`: many episodes and their summary.

use super::args::{
    BallArg, JsonArg, LayoutArg, SeedBase, Usage, WorldArg, check_outputs, check_reracks, parse_rerack_count,
};
use crate::brain::throw::Planner;
use crate::harness::game_sweep::{self, GameLine, GameSummary};
use crate::harness::jsonl::{Coverage, LineWriter, coverage_by_sweep, first_of_each};
use crate::harness::resume::{self, differs};
use crate::harness::shard::{self, ShardArg};
use crate::harness::sweep::{self, EpisodeLine, Summary, seed_base_of as base_of};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["episodes", "games"])))]
pub struct SweepArgs {
    /// Episodes: one throw each.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    episodes: Option<u64>,
    /// Whole games instead (`beerpong game`), up to --max-throws each.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    games: Option<u64>,
    /// Most throws of a game [default: 30]. (An `Option`, checked in
    /// [`sweep`]: clap's `requires` does not hold inside the group.)
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=200))]
    max_throws: Option<u64>,
    /// Re-rack a game's cups left when this many are left (as `game
    /// --rerack`, e.g. 6,3).
    #[arg(long, value_name = "COUNTS", value_delimiter = ',', value_parser = parse_rerack_count)]
    rerack: Vec<usize>,
    /// Worker threads (one simulation each).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=256))]
    jobs: u64,
    #[command(flatten)]
    base: SeedBase,
    #[command(flatten)]
    ball: BallArg,
    #[command(flatten)]
    layout: LayoutArg,
    #[command(flatten)]
    world: WorldArg,
    #[arg(long, value_enum, default_value_t = Planner::Model)]
    planner: Planner,
    /// Run only the I-th of N disjoint slices (1-based), e.g. 2/8; `auto`:
    /// this Slurm array task's or Kubernetes Indexed Job pod's slice.
    #[arg(long, value_name = "I/N|auto")]
    shard: Option<ShardArg>,
    /// With --shard auto in a Kubernetes Indexed Job: the number of shards,
    /// its completions [else from BEERPONG_SHARDS]; in a Slurm array it
    /// must equal the array's size.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    shards: Option<u64>,
    /// JSON lines, one per episode (game).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Keep the lines already in --out and run only the episodes (games)
    /// of this shard that are not there: re-running a killed task finishes
    /// it.
    #[arg(long, requires = "out")]
    resume: bool,
    #[command(flatten)]
    output: JsonArg,
}

pub fn sweep(a: SweepArgs) -> anyhow::Result<()> {
    if a.shards.is_some() && a.shard != Some(ShardArg::Auto) {
        return Err(Usage("--shards counts the shards of --shard auto: it needs --shard auto".into()).into());
    }
    if let Some(games) = a.games {
        check_reracks(&a.rerack, a.layout.get())?;
        check_outputs(&[a.out.as_deref()], &[])?;
        return sweep_games(&a, games as usize);
    }
    if !a.rerack.is_empty() {
        return Err(Usage("--rerack re-racks games: it needs --games".into()).into());
    }
    if a.max_throws.is_some() {
        return Err(Usage("--max-throws limits games: it needs --games".into()).into());
    }
    check_outputs(&[a.out.as_deref()], &[])?;
    let episodes = a.episodes.unwrap_or(0) as usize;
    let indices = this_shard(&a, episodes)?;
    let check = |l: &EpisodeLine| episode_differs(&a, episodes, l);
    let (file, done) = open_out(&a, sweep::EPISODE, &indices, |l: &EpisodeLine| l.index, check)?;
    let todo = resume::todo(&indices, &done, |l| l.index);
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    let on_done = |line: &EpisodeLine| {
        if let Some(f) = &file {
            f.write_json(&EpisodeLine {
                sweep_size: Some(episodes),
                ..line.clone()
            });
        }
        bar.inc(1);
    };
    let (base, jobs) = (a.base.seed_base, a.jobs as usize);
    let mut lines = sweep::run(&setup(&a), base, &todo, jobs, &on_done)?;
    bar.finish_and_clear();
    if let Some(f) = file {
        f.finish()?;
    }
    lines.extend(done);
    lines.sort_by_key(|l| l.index);
    let summary = Summary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}

/// How an episode line a sweep of `episodes` resumes from is not its own.
fn episode_differs(a: &SweepArgs, episodes: usize, l: &EpisodeLine) -> Option<String> {
    let layout = a.layout.get();
    let (seed, target) = sweep::episode_seed(a.base.seed_base, l.index, layout.cup_count());
    differs("seed", l.seed, seed)
        .or_else(|| differs("target cup", l.target, target))
        .or_else(|| differs("ball", l.ball, a.ball.ball))
        .or_else(|| differs("planner", l.planner, a.planner))
        .or_else(|| differs("table", l.table.unwrap_or(layout.table), layout.table))
        .or_else(|| differs("rack", l.rack.unwrap_or(layout.rack), layout.rack))
        .or_else(|| differs("sweep size", l.sweep_size.unwrap_or(episodes), episodes))
}

/// How a game line a sweep of `games` resumes from is not its own.
fn game_differs(a: &SweepArgs, games: usize, l: &GameLine) -> Option<String> {
    let report = l.report.as_ref();
    differs("seed", l.seed, game_sweep::game_seed(a.base.seed_base, l.index))
        .or_else(|| differs("ball", report.map_or(a.ball.ball, |r| r.ball), a.ball.ball))
        .or_else(|| differs("planner", report.map_or(a.planner, |r| r.planner), a.planner))
        .or_else(|| differs("sweep size", l.sweep_size.unwrap_or(games), games))
}

/// The indices of `0..n` this task runs: all, the `--shard I/N` given, or
/// with `--shard auto` the scheduler's (said on stderr, for the task's log).
fn this_shard(a: &SweepArgs, n: usize) -> anyhow::Result<Vec<usize>> {
    let shard = match a.shard {
        None => return Ok((0..n).collect()),
        Some(ShardArg::Fixed(s)) => s,
        Some(ShardArg::Auto) => {
            let shards = a.shards.map(|k| k as usize);
            let (s, source) = shard::from_env(|k| std::env::var(k).ok(), shards)?;
            eprintln!("shard {s} from {source}");
            s
        }
    };
    Ok(shard.indices(n))
}

/// The `--out` file to append to, and with `--resume` the lines of
/// `indices` it already holds (checked by `check` to be of this sweep).
fn open_out<L: serde::de::DeserializeOwned>(
    a: &SweepArgs,
    what: &str,
    indices: &[usize],
    index_of: impl Fn(&L) -> usize,
    check: impl Fn(&L) -> Option<String>,
) -> anyhow::Result<(Option<LineWriter>, Vec<L>)> {
    let Some(path) = a.out.as_deref() else {
        return Ok((None, Vec::new()));
    };
    if !a.resume {
        return Ok((Some(LineWriter::create(path)?), Vec::new()));
    }
    let done = resume::done(path, what, indices, index_of, check)?;
    eprintln!(
        "resuming {}: {} of {} done",
        path.display(),
        done.len(),
        indices.len()
    );
    Ok((Some(LineWriter::append(path)?), done))
}

fn setup(a: &SweepArgs) -> sweep::Setup {
    sweep::Setup {
        ball: a.ball.ball,
        layout: a.layout.get(),
        world: a.world.world.clone(),
        planner: a.planner,
    }
}

/// `sweep --games N`: the games' lines, then their summary.
fn sweep_games(a: &SweepArgs, games: usize) -> anyhow::Result<()> {
    let reracks = check_reracks(&a.rerack, a.layout.get())?;
    let indices = this_shard(a, games)?;
    let base = a.base.seed_base;
    let check = |l: &GameLine| game_differs(a, games, l);
    let (file, done) = open_out(a, game_sweep::GAME, &indices, |l: &GameLine| l.index, check)?;
    let todo = resume::todo(&indices, &done, |l| l.index);
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    let on_done = |line: &GameLine| {
        if let Some(f) = &file {
            f.write_json(&GameLine {
                sweep_size: Some(games),
                ..line.clone()
            });
        }
        bar.inc(1);
    };
    let (jobs, max) = (a.jobs as usize, a.max_throws.unwrap_or(30) as usize);
    let mut lines = game_sweep::run(&setup(a), base, &todo, jobs, max, &reracks, &on_done)?;
    bar.finish_and_clear();
    if let Some(f) = file {
        f.finish()?;
    }
    lines.extend(done);
    lines.sort_by_key(|l| l.index);
    let summary = GameSummary::of(&lines);
    a.output.print(&summary, || summary.to_text())
}

#[derive(Debug, Args)]
pub struct SummarizeArgs {
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

/// `summarize`: the merged lines' summary, with which indices of the sweep
/// are missing or come twice (an error after the summary, counted once).
pub fn summarize(a: SummarizeArgs) -> anyhow::Result<()> {
    if first_line(&a.files[0]).is_some_and(|l| game_sweep::is_game_line(&l)) {
        let lines = read_merged(&a, game_sweep::read_game_lines, |l| {
            (l.seed, l.index, l.sweep_size)
        })?;
        return print_merged(&a, &GameSummary::of(&lines.0), |s| s.to_text(), lines.1, "games");
    }
    let lines = read_merged(&a, sweep::read_episode_lines, |l| (l.seed, l.index, l.sweep_size))?;
    print_merged(&a, &Summary::of(&lines.0), |s| s.to_text(), lines.1, "episodes")
}

/// The first non-empty line of a file (`None` if it has none or cannot be
/// read: reading it again then reports why).
fn first_line(path: &std::path::Path) -> Option<String> {
    use std::io::BufRead;
    let file = std::io::BufReader::new(std::fs::File::open(path).ok()?);
    file.lines().map_while(|l| l.ok()).find(|l| !l.trim().is_empty())
}

/// Every line of `a.files` (`read` each), the first of each (seed, index)
/// kept, and each sweep's coverage among them; `id` gives a line's seed,
/// index and sweep size.
fn read_merged<L>(
    a: &SummarizeArgs,
    read: impl Fn(&std::path::Path) -> crate::Result<Vec<L>>,
    id: impl Fn(&L) -> (u64, usize, Option<usize>),
) -> anyhow::Result<(Vec<L>, Vec<Coverage>)> {
    let mut lines = Vec::new();
    for f in &a.files {
        lines.extend(read(f)?);
    }
    let coverage = coverage_by_sweep(lines.iter().map(|l| {
        let (seed, index, size) = id(l);
        (base_of(seed, index), index, size)
    }));
    let lines = first_of_each(lines, |l| {
        let (seed, index, _) = id(l);
        (seed, index)
    });
    Ok((lines, coverage))
}

/// A summary of merged lines and the coverage of each sweep among them, as
/// JSON or text.
#[derive(serde::Serialize)]
struct Merged<'a, S> {
    #[serde(flatten)]
    summary: &'a S,
    sweeps: &'a [Coverage],
}

fn print_merged<S: serde::Serialize>(
    a: &SummarizeArgs,
    summary: &S,
    text: impl FnOnce(&S) -> String,
    sweeps: Vec<Coverage>,
    what: &str,
) -> anyhow::Result<()> {
    let merged = Merged {
        summary,
        sweeps: &sweeps,
    };
    a.output.print(&merged, || {
        let mut s = text(summary);
        for c in sweeps.iter().filter(|c| c.check().is_ok()) {
            s.push_str(&format!(
                "seed base {}: all {} {what} of the sweep, each once\n",
                c.seed_base, c.expected
            ));
        }
        s
    })?;
    // Every incomplete sweep is named (on stderr) before the error.
    let problems: Vec<_> = sweeps.iter().filter_map(|c| c.check().err()).collect();
    for p in problems.iter().skip(1) {
        eprintln!("error: {p}");
    }
    problems.into_iter().next().map_or(Ok(()), |p| Err(p.into()))
}
