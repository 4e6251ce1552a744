//! `beerpong sensitivity`: the first-throw hit rate, with its 95 % Wilson
//! interval, in the nominal world, with each uncertainty source alone at its
//! realistic range, and with all of them together — per ball and planner.
//! A benchmark, not a test: the numbers are measured, never asserted.

use crate::brain::throw::Planner;
use crate::error::Result;
use crate::harness::sweep::{self, EpisodeLine};
use crate::plant::BallKind;
use crate::world::uncertainty::{Source, WorldConfig, WorldSpec};
use serde::Serialize;

/// The 95 % Wilson score interval of `hits` out of `n` (z = 1.96).
pub fn wilson(hits: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (n, p, z) = (n as f64, hits as f64 / n as f64, 1.959_963_984_540_054);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Which world a row runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RowWorld {
    Nominal,
    Alone(Source),
    All,
}

impl RowWorld {
    fn spec(self, config: &WorldConfig) -> WorldSpec {
        match self {
            RowWorld::Nominal => WorldSpec::Nominal,
            RowWorld::Alone(source) => WorldSpec::Isolated(Box::new(config.clone()), source),
            RowWorld::All => WorldSpec::Drawn(Box::new(config.clone())),
        }
    }

    pub fn name(self) -> String {
        match self {
            RowWorld::Nominal => "nominal".into(),
            RowWorld::Alone(s) => format!("{} alone", s.name()),
            RowWorld::All => "all together".into(),
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub ball: BallKind,
    pub planner: Planner,
    pub world: RowWorld,
    pub episodes: usize,
    pub hits: usize,
    pub hit_rate: f64,
    pub wilson_lo: f64,
    pub wilson_hi: f64,
    /// Episodes that ended in an error (no throw: a failed grasp, a cup out
    /// of reach); they count as misses.
    pub errors: usize,
    /// Why: one line per episode that ended in an error (seed, cup, error).
    pub failures: Vec<String>,
    pub mean_miss_m: f64,
}

impl Row {
    fn of(ball: BallKind, planner: Planner, world: RowWorld, lines: &[EpisodeLine]) -> Row {
        let hits = lines.iter().filter(|l| l.hit == Some(true)).count();
        let failures: Vec<String> = lines
            .iter()
            .filter_map(|l| {
                let e = l.error.as_ref()?;
                Some(format!("seed {} cup {}: {e}", l.seed, l.target))
            })
            .collect();
        let misses: Vec<f64> = lines.iter().filter_map(|l| l.miss_m).collect();
        let (wilson_lo, wilson_hi) = wilson(hits, lines.len());
        Row {
            ball,
            planner,
            world,
            episodes: lines.len(),
            hits,
            hit_rate: hits as f64 / lines.len().max(1) as f64,
            wilson_lo,
            wilson_hi,
            errors: failures.len(),
            failures,
            mean_miss_m: misses.iter().sum::<f64>() / misses.len().max(1) as f64,
        }
    }

    /// The row as a Markdown table line.
    pub fn to_markdown(&self) -> String {
        format!(
            "| {:?} | {:?} | {} | {} | {}/{} | **{:.1} %** ({:.1}–{:.1}) | {} | {:.1} mm |",
            self.ball,
            self.planner,
            self.world.name(),
            self.episodes,
            self.hits,
            self.episodes,
            100.0 * self.hit_rate,
            100.0 * self.wilson_lo,
            100.0 * self.wilson_hi,
            self.errors,
            1e3 * self.mean_miss_m
        )
    }
}

/// What to measure.
#[derive(Debug, Clone)]
pub struct Plan {
    pub balls: Vec<BallKind>,
    pub planners: Vec<Planner>,
    /// Episodes of the nominal and the one-source rows.
    pub episodes: usize,
    /// Episodes of the all-together rows.
    pub all_episodes: usize,
    pub config: WorldConfig,
    pub seed_base: u64,
    pub jobs: usize,
    /// Whether to run a row per source (else only nominal and all together).
    pub sources: bool,
}

/// Runs every row of `plan`; `on_row` sees each as it is done.
pub fn run(plan: &Plan, on_episode: &(dyn Fn() + Sync), on_row: &mut dyn FnMut(&Row)) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let worlds = row_worlds(plan);
    for &ball in &plan.balls {
        for &planner in &plan.planners {
            for &world in &worlds {
                let n = if world == RowWorld::All {
                    plan.all_episodes
                } else {
                    plan.episodes
                };
                let indices: Vec<usize> = (0..n).collect();
                let setup = sweep::Setup {
                    ball,
                    layout: Default::default(),
                    world: world.spec(&plan.config),
                    planner,
                };
                let lines = sweep::run(&setup, plan.seed_base, &indices, plan.jobs, &|_| on_episode())?;
                let row = Row::of(ball, planner, world, &lines);
                on_row(&row);
                rows.push(row);
            }
        }
    }
    Ok(rows)
}

/// The worlds of a ball's and planner's rows, in table order.
fn row_worlds(plan: &Plan) -> Vec<RowWorld> {
    let sources: &[Source] = if plan.sources { &Source::ALL } else { &[] };
    std::iter::once(RowWorld::Nominal)
        .chain(sources.iter().map(|&s| RowWorld::Alone(s)))
        .chain(std::iter::once(RowWorld::All))
        .collect()
}

/// Episodes `plan` runs in all.
pub fn total_episodes(plan: &Plan) -> usize {
    let per: usize = row_worlds(plan)
        .iter()
        .map(|w| {
            if *w == RowWorld::All {
                plan.all_episodes
            } else {
                plan.episodes
            }
        })
        .sum();
    per * plan.balls.len() * plan.planners.len()
}

/// The Markdown table of the rows.
pub fn to_markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| ball | planner | world | episodes | hits | hit rate (95 % Wilson) | errors | mean miss |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&r.to_markdown());
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_intervals_match_published_values() {
        // Wilson (1927) / Newcombe (1998) table: 81/263 -> 0.2553-0.3662.
        let (lo, hi) = wilson(81, 263);
        assert!(
            (lo - 0.2553).abs() < 5e-4 && (hi - 0.3662).abs() < 5e-4,
            "{lo} {hi}"
        );
        // All hits: the upper bound is 1, the lower bound below it.
        let (lo, hi) = wilson(60, 60);
        assert!(
            (lo - 0.9398).abs() < 5e-4 && (hi - 1.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert_eq!(wilson(0, 0), (0.0, 1.0));
    }
}
