//! Many games (`sweep --games N`): run on worker threads, written as JSON
//! lines, summarized (`summarize` reads them back) with the throws it took
//! to clear the rack and the hit rate by throw index.

use crate::error::Result;
use crate::harness::game::{self, GameReport};
use crate::harness::sensitivity::wilson;
use crate::harness::sweep::{Setup, episode_seed, on_threads};
use crate::world::World;
use crate::world::rerack::Reracks;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One game of a sweep: its report, or the error that ended it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GameLine {
    pub index: usize,
    #[serde(default)]
    pub error: Option<String>,
    #[serde(flatten)]
    pub report: Option<GameReport>,
    /// The seed (also in the report; here for games that failed).
    #[serde(rename = "game_seed")]
    pub seed: u64,
    /// The games of the whole sweep (all shards), as in an episode line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_size: Option<usize>,
}

/// Runs games `indices` of `setup` (at most `max_throws` throws each, the
/// cups re-racked at `reracks`) on `jobs` threads; `on_done` sees each line.
pub fn run(
    setup: &Setup,
    seed_base: u64,
    indices: &[usize],
    jobs: usize,
    max_throws: usize,
    reracks: &Reracks,
    on_done: &(dyn Fn(&GameLine) + Sync),
) -> Result<Vec<GameLine>> {
    let make = || -> Result<_> {
        let world = World::load_layout(setup.ball, setup.layout, setup.world.clone())?.with_camera()?;
        let brain = crate::brain::player(setup.ball, setup.layout, setup.planner)?;
        Ok((world, brain))
    };
    let work = |(world, brain): &mut (World, Box<dyn crate::brain::Brain + Send>), index: usize| {
        let seed = game_seed(seed_base, index);
        let played = game::game(
            world,
            brain.as_mut(),
            setup.planner,
            seed,
            max_throws,
            reracks,
            None,
        );
        GameLine {
            index,
            seed,
            error: played.as_ref().err().map(|e| e.to_string()),
            report: played.ok(),
            sweep_size: None,
        }
    };
    on_threads(indices, jobs, make, work, on_done, |l| l.index)
}

/// The seed of game `index` of a sweep from `seed_base`.
pub fn game_seed(seed_base: u64, index: usize) -> u64 {
    episode_seed(seed_base, index, 1).0
}

/// Whether a JSON line is a game's (it has a throw log or names a game seed).
pub fn is_game_line(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| v.get("game_seed").is_some())
}

/// Reads a game sweep's JSON lines, skipping blank lines (and a cut last
/// line, with a warning).
pub fn read_game_lines(path: &Path) -> Result<Vec<GameLine>> {
    crate::harness::jsonl::read_json_lines(path, GAME)
}

/// What a game line is, in errors.
pub const GAME: &str = "a game";

/// Hits of some throws, with the 95 % Wilson interval of their rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HitRate {
    pub throws: usize,
    pub hits: usize,
    pub hit_rate: f64,
    pub wilson_lo: f64,
    pub wilson_hi: f64,
}

impl HitRate {
    pub fn of(hits: usize, throws: usize) -> HitRate {
        let (wilson_lo, wilson_hi) = wilson(hits, throws);
        HitRate {
            throws,
            hits,
            hit_rate: hits as f64 / throws.max(1) as f64,
            wilson_lo,
            wilson_hi,
        }
    }

    /// "7/8 87.5 % (52.9–97.8)", padded as `{:>4}/{:<4} {:5.1}` if `padded`.
    fn text(&self, padded: bool) -> String {
        let (lo, hi) = (100.0 * self.wilson_lo, 100.0 * self.wilson_hi);
        let pct = 100.0 * self.hit_rate;
        if padded {
            format!(
                "{:>4}/{:<4} {pct:5.1} % ({lo:.1}–{hi:.1})",
                self.hits, self.throws
            )
        } else {
            format!("{}/{} {pct:.1} % ({lo:.1}–{hi:.1})", self.hits, self.throws)
        }
    }
}

/// Hits of the throws with one index (1 = each game's first throw).
#[derive(Debug, Clone, Serialize)]
pub struct ThrowIndexRate {
    pub throw: usize,
    #[serde(flatten)]
    pub rate: HitRate,
}

/// The summary of a game sweep.
#[derive(Debug, Clone, Serialize)]
pub struct GameSummary {
    pub games: usize,
    pub failed: usize,
    pub failures: Vec<String>,
    pub cleared: usize,
    /// Throws to clear, over the games cleared: median and 90th percentile.
    pub throws_to_clear_median: Option<f64>,
    pub throws_to_clear_p90: Option<f64>,
    /// How many games took each number of throws to clear (index = throws).
    pub throws_to_clear_histogram: Vec<usize>,
    pub throws: usize,
    pub hits: usize,
    pub hit_rate: f64,
    pub by_throw_index: Vec<ThrowIndexRate>,
    /// Hits of every game's throws from the fourth on, pooled: the figure
    /// issue 10's floor (97 %) is set on, once the brain has seen a few of
    /// its own landings. The first three stay in `by_throw_index`.
    pub from_fourth: ThrowsFromRate,
}

/// Throw index from which `GameSummary::from_fourth` pools the throws.
pub const FROM_THROW: usize = 4;

/// Hits of the throws with index `from_throw` and later, pooled over games.
#[derive(Debug, Clone, Serialize)]
pub struct ThrowsFromRate {
    pub from_throw: usize,
    #[serde(flatten)]
    pub rate: HitRate,
}

impl ThrowsFromRate {
    fn of(by_index: &[ThrowIndexRate], from_throw: usize) -> ThrowsFromRate {
        let later = by_index.iter().filter(|r| r.throw >= from_throw);
        let (throws, hits) = later.fold((0, 0), |(t, h), r| (t + r.rate.throws, h + r.rate.hits));
        ThrowsFromRate {
            from_throw,
            rate: HitRate::of(hits, throws),
        }
    }
}

impl GameSummary {
    pub fn of(lines: &[GameLine]) -> GameSummary {
        let reports: Vec<&GameReport> = lines.iter().filter_map(|l| l.report.as_ref()).collect();
        let failures: Vec<String> = lines
            .iter()
            .filter_map(|l| {
                l.error
                    .as_ref()
                    .map(|e| format!("game {} (seed {}): {e}", l.index, l.seed))
            })
            .collect();
        let mut to_clear: Vec<usize> = reports.iter().filter_map(|r| r.throws_to_clear).collect();
        to_clear.sort_unstable();
        let mut histogram = vec![0; to_clear.last().map_or(0, |m| m + 1)];
        for n in &to_clear {
            histogram[*n] += 1;
        }
        let longest = reports.iter().map(|r| r.throw_log.len()).max().unwrap_or(0);
        let by_throw_index: Vec<ThrowIndexRate> = (0..longest)
            .map(|i| {
                let at: Vec<bool> = reports
                    .iter()
                    .filter_map(|r| r.throw_log.get(i).map(|t| t.landed_cup.is_some()))
                    .collect();
                let hits = at.iter().filter(|h| **h).count();
                ThrowIndexRate {
                    throw: i + 1,
                    rate: HitRate::of(hits, at.len()),
                }
            })
            .collect();
        let (throws, hits) = reports
            .iter()
            .fold((0, 0), |(t, h), r| (t + r.throws, h + r.hits));
        GameSummary {
            games: lines.len(),
            failed: failures.len(),
            failures,
            cleared: to_clear.len(),
            throws_to_clear_median: quantile(&to_clear, 0.5),
            throws_to_clear_p90: quantile(&to_clear, 0.9),
            throws_to_clear_histogram: histogram,
            throws,
            hits,
            hit_rate: hits as f64 / throws.max(1) as f64,
            from_fourth: ThrowsFromRate::of(&by_throw_index, FROM_THROW),
            by_throw_index,
        }
    }

    pub fn to_text(&self) -> String {
        let f = |q: Option<f64>| q.map_or("—".to_owned(), |v| format!("{v}"));
        let mut s = format!(
            "{} games ({} failed): {} cleared, throws to clear median {}, 90th percentile {}; {} of {} throws hit ({:.1} %)\n",
            self.games,
            self.failed,
            self.cleared,
            f(self.throws_to_clear_median),
            f(self.throws_to_clear_p90),
            self.hits,
            self.throws,
            100.0 * self.hit_rate
        );
        let r = &self.from_fourth;
        s.push_str(&format!(
            "  from throw {}: {}\n",
            r.from_throw,
            r.rate.text(false)
        ));
        for r in &self.by_throw_index {
            s.push_str(&format!("  throw {:>2}: {}\n", r.throw, r.rate.text(true)));
        }
        for e in &self.failures {
            s.push_str(&format!("  {e}\n"));
        }
        s
    }
}

/// The `q` quantile of sorted values (nearest rank); `None` if empty.
fn quantile(sorted: &[usize], q: f64) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| sorted[((q * n as f64).ceil() as usize).clamp(1, n) - 1] as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::game::ThrowLine;

    fn game(index: usize, hits: &[bool], cups: usize) -> GameLine {
        let throw_log: Vec<ThrowLine> = hits
            .iter()
            .map(|h| ThrowLine {
                target: 0,
                target_cup: Some(0),
                belief_error_m: Some(0.001),
                landed_cup: h.then_some(0),
                miss_m: Some(0.01),
                observed_landing: None,
                observed_fit: None,
                cycle_s: None,
                since_last_release_s: None,
                landing: None,
                swing: None,
                target_rim: None,
            })
            .collect();
        let n_hits = hits.iter().filter(|h| **h).count();
        let cleared = n_hits == cups;
        GameLine {
            index,
            seed: index as u64,
            error: None,
            report: Some(GameReport {
                seed: index as u64,
                rack: Default::default(),
                table: Default::default(),
                ball: Default::default(),
                planner: crate::brain::throw::Planner::Model,
                world: None,
                throws: hits.len(),
                hits: n_hits,
                cleared,
                cups_left: cups - n_hits,
                throws_to_clear: cleared.then_some(hits.len()),
                throw_log,
                reracks: Vec::new(),
                reracks_seen: Vec::new(),
                sim_time_s: 1.0,
                wall_time_s: 1.0,
            }),
            sweep_size: None,
        }
    }

    #[test]
    fn a_game_summary_counts_throws_to_clear_and_hits_by_throw_index() {
        let lines = [
            game(0, &[true; 6], 6),
            game(1, &[false, true, true, false, true, true, true, true], 6),
            game(2, &[false, false, true], 6),
            GameLine {
                index: 3,
                seed: 3,
                error: Some("no ball".into()),
                report: None,
                sweep_size: None,
            },
        ];
        let s = GameSummary::of(&lines);
        assert_eq!((s.games, s.failed, s.cleared), (4, 1, 2));
        assert_eq!(
            (s.throws_to_clear_median, s.throws_to_clear_p90),
            (Some(6.0), Some(8.0))
        );
        assert_eq!(s.throws_to_clear_histogram[6], 1);
        assert_eq!(s.throws_to_clear_histogram[8], 1);
        assert_eq!((s.throws, s.hits), (17, 13));
        let first = &s.by_throw_index[0].rate;
        assert_eq!((first.throws, first.hits), (3, 1));
        assert_eq!(s.by_throw_index[7].rate.throws, 1);
        // From the fourth throw: game 1's throws 4–8 (4 of 5 hit) and game
        // 0's throws 4–6 (3 of 3); game 2 has only three throws.
        let later = &s.from_fourth;
        assert_eq!((later.from_throw, later.rate.throws, later.rate.hits), (4, 8, 7));
        assert!(later.rate.wilson_lo < 7.0 / 8.0 && 7.0 / 8.0 < later.rate.wilson_hi);
        assert!(s.to_text().contains("from throw 4: 7/8 87.5 %"));
        assert!(s.to_text().contains("  throw  1:    1/3     33.3 %"));
        // The JSON keeps each rate's fields beside its index.
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(json["from_fourth"]["from_throw"], 4);
        assert_eq!(json["from_fourth"]["hits"], 7);
        assert_eq!(json["by_throw_index"][0]["throws"], 3);
        // Written and read back as JSON lines; told apart from episodes.
        let text = serde_json::to_string(&lines[1]).unwrap();
        assert!(is_game_line(&text));
        let back: GameLine = serde_json::from_str(&text).unwrap();
        assert_eq!(back.report.unwrap().throws, 8);
        let failed: GameLine = serde_json::from_str(&serde_json::to_string(&lines[3]).unwrap()).unwrap();
        assert!(failed.report.is_none() && failed.error.is_some());
        assert!(!is_game_line(r#"{"index":0,"seed":1,"target":0}"#));
    }

    #[test]
    fn quantiles_are_nearest_rank() {
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[6, 7, 8, 9, 10], 0.5), Some(8.0));
        assert_eq!(quantile(&[6, 7, 8, 9, 10], 0.9), Some(10.0));
        assert_eq!(quantile(&[6], 0.9), Some(6.0));
    }
}
