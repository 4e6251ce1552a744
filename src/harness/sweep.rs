//! Many episodes: seeds, parallel workers (one simulation per thread),
//! shards for batch schedulers, JSON lines out, and the summary table.

use crate::brain::throw::Planner;
use crate::error::{Error, Result};
pub use crate::harness::jsonl::read_json_lines;
use crate::harness::play::{self, PlayReport};
pub use crate::harness::shard::Shard;
use crate::layout::{Layout, Rack, Table};
use crate::plant::{BallKind, SEED_RACK_CUPS};
use crate::world::World;
use crate::world::uncertainty::{WorldDraw, WorldSpec};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One episode's outcome, as written to the JSON lines file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EpisodeLine {
    pub index: usize,
    pub seed: u64,
    pub target: usize,
    pub ball: BallKind,
    #[serde(default)]
    pub planner: Planner,
    /// The table and rack it was played on (absent in lines written before
    /// they were recorded), so that a report can group episodes with the
    /// games of the same setup.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<Table>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack: Option<Rack>,
    pub hit: Option<bool>,
    pub landed_cup: Option<usize>,
    pub miss_m: Option<f64>,
    /// The miss along the throw (+ long) and across it (+ left), m
    /// (absent in lines written before they were recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub miss_along_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub miss_across_m: Option<f64>,
    pub wall_time_s: Option<f64>,
    pub sim_time_s: Option<f64>,
    #[serde(default)]
    pub step_share: Option<f64>,
    /// Wall time (s) the episode's world spent stepping
    /// ([`PlayReport::world_step_s`]; absent in lines written before it was
    /// recorded): `wall_time_s / world_step_s` is the brain's overhead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world_step_s: Option<f64>,
    /// Wall time (s) the episode's camera spent imaging
    /// ([`PlayReport::imaging_s`]; absent in lines written before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imaging_s: Option<f64>,
    /// The plan's imagined swings ([`PlayReport::rollouts`]; absent in
    /// lines written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rollouts: Option<usize>,
    pub error: Option<String>,
    /// The world's parameters drawn for the episode (absent when nominal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world: Option<WorldDraw>,
    /// The episodes of the whole sweep (all shards), so that `summarize`
    /// can tell which are missing (absent in lines from before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_size: Option<usize>,
}

impl EpisodeLine {
    fn from_report(index: usize, layout: Layout, r: &PlayReport) -> EpisodeLine {
        EpisodeLine {
            index,
            seed: r.seed,
            target: r.target,
            ball: r.ball,
            planner: r.planner,
            table: Some(layout.table),
            rack: Some(layout.rack),
            hit: Some(r.hit),
            landed_cup: r.landed_cup,
            miss_m: Some(r.miss_m),
            miss_along_m: r.miss_along_m,
            miss_across_m: r.miss_across_m,
            wall_time_s: Some(r.wall_time_s),
            sim_time_s: Some(r.sim_time_s),
            step_share: Some(r.step_share),
            world_step_s: Some(r.world_step_s),
            imaging_s: Some(r.imaging_s),
            rollouts: Some(r.rollouts),
            error: None,
            world: r.world.clone(),
            sweep_size: None,
        }
    }
}

/// Episode `index` of a sweep over a rack of `cups`: a well-mixed seed, and
/// cups in turn.
pub fn episode_seed(seed_base: u64, index: usize, cups: usize) -> (u64, usize) {
    // SplitMix64: neighbouring indices get unrelated seeds.
    let mut z = seed_base.wrapping_add((index as u64 + 1).wrapping_mul(GOLDEN));
    z = (z ^ (z >> 30)).wrapping_mul(MIX_1);
    z = (z ^ (z >> 27)).wrapping_mul(MIX_2);
    (z ^ (z >> 31), index % cups.max(1))
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
const MIX_1: u64 = 0xBF58_476D_1CE4_E5B9;
const MIX_2: u64 = 0x94D0_49BB_1331_11EB;

/// The seed base of the sweep whose episode (or game) `index` has `seed`:
/// [`episode_seed`] undone (each of its steps is a bijection), so that
/// merged lines tell their sweeps apart without recording the base.
pub fn seed_base_of(seed: u64, index: usize) -> u64 {
    let mut z = unshift(seed, 31).wrapping_mul(inverse(MIX_2));
    z = unshift(z, 27).wrapping_mul(inverse(MIX_1));
    unshift(z, 30).wrapping_sub((index as u64 + 1).wrapping_mul(GOLDEN))
}

/// The inverse of `z ^ (z >> s)`: each pass fixes `s` more high bits.
fn unshift(z: u64, s: u32) -> u64 {
    (0..64 / s).fold(z, |y, _| z ^ (y >> s))
}

/// The inverse of an odd `m` modulo 2^64 (Newton's iteration doubles the
/// correct low bits each step: 5 steps from 3 bits give 96).
fn inverse(m: u64) -> u64 {
    (0..5).fold(m, |x, _| x.wrapping_mul(2u64.wrapping_sub(m.wrapping_mul(x))))
}

/// The I-th (1-based) of N disjoint slices of `0..episodes`.
pub fn shard_indices(episodes: usize, (i, n): (usize, usize)) -> Result<Vec<usize>> {
    Ok(Shard::new(i, n)?.indices(episodes))
}

/// Reads a sweep's JSON lines (`sweep --out`), skipping blank lines; a line
/// that is not an episode is an error naming the file and the line (a cut
/// last line, from a killed task, is skipped with a warning).
pub fn read_episode_lines(path: &Path) -> Result<Vec<EpisodeLine>> {
    read_json_lines(path, EPISODE)
}

/// What an episode line is, in errors.
pub const EPISODE: &str = "an episode";

/// What every episode of a sweep plays with: the ball, the table and rack,
/// the world's ranges and the planner.
#[derive(Debug, Clone)]
pub struct Setup {
    pub ball: BallKind,
    pub layout: Layout,
    pub world: WorldSpec,
    pub planner: Planner,
}

/// Runs `work` on each of `indices` on `jobs` threads, each with its own
/// state from `make` (a world and a brain, loaded once per thread);
/// `on_done` sees each line as it comes; the lines are returned in the
/// order of their `index_of`.
pub fn on_threads<S, L: Send>(
    indices: &[usize],
    jobs: usize,
    make: impl Fn() -> Result<S> + Sync,
    work: impl Fn(&mut S, usize) -> L + Sync,
    on_done: &(dyn Fn(&L) + Sync),
    index_of: impl Fn(&L) -> usize,
) -> Result<Vec<L>> {
    let next = AtomicUsize::new(0);
    let lines = Mutex::new(Vec::with_capacity(indices.len()));
    std::thread::scope(|s| -> Result<()> {
        let handles: Vec<_> = (0..jobs.clamp(1, indices.len().max(1)))
            .map(|_| {
                s.spawn(|| -> Result<()> {
                    let mut state = make()?;
                    while let Some(&index) = indices.get(next.fetch_add(1, Ordering::Relaxed)) {
                        let line = work(&mut state, index);
                        on_done(&line);
                        lines.lock().unwrap_or_else(|p| p.into_inner()).push(line);
                    }
                    Ok(())
                })
            })
            .collect();
        for h in handles {
            h.join().map_err(|_| Error::WorkerPanicked)??;
        }
        Ok(())
    })?;
    let mut lines = lines.into_inner().unwrap_or_else(|p| p.into_inner());
    lines.sort_by_key(index_of);
    Ok(lines)
}

/// Runs the episodes `indices` of `setup` on `jobs` threads; `on_done` sees
/// each line.
pub fn run(
    setup: &Setup,
    seed_base: u64,
    indices: &[usize],
    jobs: usize,
    on_done: &(dyn Fn(&EpisodeLine) + Sync),
) -> Result<Vec<EpisodeLine>> {
    let Setup {
        ball,
        layout,
        ref world,
        planner,
    } = *setup;
    let make = || -> Result<_> {
        let w = World::load_layout(ball, layout, world.clone())?.with_camera()?;
        let brain = crate::brain::player(ball, w.truth().layout, planner)?;
        Ok((w, brain))
    };
    let work = |(world, brain): &mut (World, Box<dyn crate::brain::Brain + Send>), index: usize| {
        let (seed, target) = episode_seed(seed_base, index, world.truth().ids.cups.len());
        match play::play(world, brain.as_mut(), planner, seed, target, None) {
            Ok(r) => EpisodeLine::from_report(index, layout, &r),
            Err(e) => EpisodeLine {
                index,
                seed,
                target,
                ball,
                planner,
                table: Some(layout.table),
                rack: Some(layout.rack),
                hit: None,
                landed_cup: None,
                miss_m: None,
                miss_along_m: None,
                miss_across_m: None,
                wall_time_s: None,
                sim_time_s: None,
                step_share: None,
                world_step_s: None,
                imaging_s: None,
                rollouts: None,
                error: Some(e.to_string()),
                world: world.drawn().cloned(),
                sweep_size: None,
            },
        }
    };
    on_threads(indices, jobs, make, work, on_done, |l| l.index)
}

/// Hit rate overall and per cup, misses, failures.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub episodes: usize,
    pub hits: usize,
    pub hit_rate: f64,
    /// Per target cup: (episodes, hits).
    pub per_cup: Vec<(usize, usize)>,
    pub mean_miss_m: f64,
    pub worst_miss_m: f64,
    pub other_cup: usize,
    pub failed: usize,
    pub failures: Vec<String>,
    pub mean_wall_time_s: f64,
    /// Mean share of an episode's wall time inside `mj_step`.
    pub mean_step_share: f64,
}

impl Summary {
    pub fn of(lines: &[EpisodeLine]) -> Summary {
        let cups = lines
            .iter()
            .map(|l| l.target + 1)
            .max()
            .unwrap_or(0)
            .max(SEED_RACK_CUPS);
        let mut per_cup = vec![(0, 0); cups];
        let mut misses = Vec::new();
        let (mut hits, mut other, mut wall, mut n_wall) = (0, 0, 0.0, 0);
        let mut failures = Vec::new();
        for l in lines {
            if let Some(c) = per_cup.get_mut(l.target) {
                c.0 += 1;
            }
            match (&l.error, l.hit) {
                (Some(e), _) => failures.push(format!("seed {} cup {}: {e}", l.seed, l.target)),
                (None, Some(h)) => {
                    if h {
                        hits += 1;
                        per_cup[l.target].1 += 1;
                    } else if l.landed_cup.is_some() {
                        other += 1;
                    }
                    if let Some(m) = l.miss_m {
                        misses.push(m);
                    }
                }
                _ => {}
            }
            if let Some(w) = l.wall_time_s {
                wall += w;
                n_wall += 1;
            }
        }
        let n = lines.len();
        Summary {
            episodes: n,
            hits,
            hit_rate: if n > 0 { hits as f64 / n as f64 } else { 0.0 },
            per_cup,
            mean_miss_m: if misses.is_empty() {
                0.0
            } else {
                misses.iter().sum::<f64>() / misses.len() as f64
            },
            worst_miss_m: misses.iter().cloned().fold(0.0, f64::max),
            other_cup: other,
            failed: failures.len(),
            failures,
            mean_wall_time_s: if n_wall > 0 { wall / n_wall as f64 } else { 0.0 },
            mean_step_share: {
                let v: Vec<f64> = lines.iter().filter_map(|l| l.step_share).collect();
                if v.is_empty() {
                    0.0
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                }
            },
        }
    }

    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{} episodes: {} hits ({:.1} %), {} in another cup, {} failed; miss mean {:.1} mm, worst {:.1} mm; {:.2} s wall per episode, {:.0} % of it in mj_step\n",
            self.episodes,
            self.hits,
            100.0 * self.hit_rate,
            self.other_cup,
            self.failed,
            1e3 * self.mean_miss_m,
            1e3 * self.worst_miss_m,
            self.mean_wall_time_s,
            100.0 * self.mean_step_share
        );
        s.push_str("cup  episodes  hits  rate\n");
        for (k, (n, h)) in self.per_cup.iter().enumerate() {
            // A cup no episode aimed at (in a shard, say) has no rate.
            let rate = if *n > 0 {
                format!("{:5.1} %", 100.0 * *h as f64 / *n as f64)
            } else {
                format!("{:>7}", "—")
            };
            s.push_str(&format!("{k:>3}  {n:>8}  {h:>4}  {rate}\n"));
        }
        for f in self.failures.iter().take(20) {
            s.push_str(&format!("  failed: {f}\n"));
        }
        if self.failures.len() > 20 {
            s.push_str(&format!("  ... and {} more\n", self.failures.len() - 20));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(index: usize, hit: bool) -> EpisodeLine {
        EpisodeLine {
            index,
            seed: 7 + index as u64,
            target: index % SEED_RACK_CUPS,
            ball: BallKind::Seed,
            planner: Planner::Model,
            table: None,
            rack: None,
            hit: Some(hit),
            landed_cup: hit.then_some(index % SEED_RACK_CUPS),
            miss_m: Some(0.01),
            miss_along_m: Some(-0.01),
            miss_across_m: Some(0.0),
            wall_time_s: Some(1.0),
            sim_time_s: Some(4.0),
            step_share: Some(0.5),
            world_step_s: Some(0.6),
            imaging_s: Some(0.1),
            rollouts: Some(7),
            error: None,
            world: None,
            sweep_size: None,
        }
    }

    #[test]
    fn episode_lines_round_trip_and_bad_lines_name_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.jsonl");
        let writer = crate::harness::jsonl::LineWriter::create(&path).unwrap();
        writer.write_json(&line(0, true));
        writer.write_json(&line(1, false));
        writer.finish().unwrap();
        let lines = read_episode_lines(&path).unwrap();
        assert_eq!(lines.len(), 2);
        assert_eq!(Summary::of(&lines).hits, 1);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, text.replace('\n', "\n\n") + "{\"index\": 2}\n").unwrap();
        let err = read_episode_lines(&path).unwrap_err();
        match &err {
            Error::Parse { path: p, line, .. } => assert_eq!((p, *line), (&path, 5)),
            other => panic!("{other:?}"),
        }
        assert!(
            err.to_string().contains("a.jsonl:5: not an episode line"),
            "{err}"
        );
        let err = read_episode_lines(&dir.path().join("none.jsonl"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("none.jsonl"), "{err}");
    }

    #[test]
    fn the_seed_base_is_found_from_any_episode_seed() {
        for base in [0, 1, 3, 42, u64::MAX, 0x1234_5678_9ABC_DEF0] {
            for index in [0, 1, 5, 199, 1_000_003, usize::MAX] {
                let (seed, _) = episode_seed(base, index, 6);
                assert_eq!(seed_base_of(seed, index), base, "{base} {index}");
            }
        }
        assert_ne!(seed_base_of(episode_seed(1, 4, 6).0, 5), 1);
    }

    #[test]
    fn a_cup_no_episode_aimed_at_has_no_rate() {
        // A shard of every third episode aims at cups 0 and 3 only.
        let text = Summary::of(&[line(0, true), line(3, false)]).to_text();
        let row = |k: usize| {
            text.lines()
                .find(|l| l.starts_with(&format!("{k:>3}  ")))
                .unwrap()
                .to_owned()
        };
        assert!(row(0).ends_with("100.0 %"), "{text}");
        assert!(row(3).ends_with("  0.0 %"), "{text}");
        for k in [1, 2, 4, 5] {
            assert!(row(k).ends_with('—') && !row(k).contains('%'), "{text}");
        }
    }
}
