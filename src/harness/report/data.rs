//! The report's input: the game and episode lines of sweep files, grouped
//! by what they were played with (ball, table, rack) and by planner, and
//! the numbers the page shows of each group.

use crate::brain::throw::Planner;
use crate::error::{Error, Result};
use crate::harness::game::GameReport;
use crate::harness::game_sweep::{self, GameLine, GameSummary};
use crate::harness::sensitivity::wilson;
use crate::harness::sweep::{self, EpisodeLine, Summary};
use crate::layout::{Layout, Rack, Table};
use crate::plant::BallKind;
use std::path::{Path, PathBuf};

/// What a group played with; a table or rack is `None` for episode lines
/// written before they were recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Setup {
    pub ball: BallKind,
    pub table: Option<Table>,
    pub rack: Option<Rack>,
}

impl Setup {
    fn of_game(r: &GameReport) -> Setup {
        Setup {
            ball: r.ball,
            table: Some(r.table),
            rack: Some(r.rack),
        }
    }

    fn of_episode(l: &EpisodeLine) -> Setup {
        Setup {
            ball: l.ball,
            table: l.table,
            rack: l.rack,
        }
    }

    /// The layout, where both table and rack are known.
    pub fn layout(&self) -> Option<Layout> {
        Some(Layout::new(self.table?, self.rack?))
    }

    /// A heading: "seed ball, seed table, six rack".
    pub fn title(&self) -> String {
        let ball = match self.ball {
            BallKind::Seed => "seed ball",
            BallKind::Pingpong => "ping-pong ball",
        };
        let table = self
            .table
            .map_or("table not recorded".to_owned(), |t| format!("{} table", t.name()));
        let rack = self
            .rack
            .map_or("rack not recorded".to_owned(), |r| format!("{} rack", r.name()));
        format!("{ball}, {table}, {rack}")
    }
}

/// The planner's name as the command line spells it.
pub fn planner_name(p: Planner) -> &'static str {
    match p {
        Planner::Model => "model",
        Planner::Seed => "seed",
    }
}

/// The lines of one setup and one planner.
#[derive(Debug, Clone)]
pub struct Group {
    pub setup: Setup,
    pub planner: Planner,
    pub games: Vec<GameLine>,
    pub episodes: Vec<EpisodeLine>,
}

impl Group {
    /// The reports of the games that did not fail.
    pub fn reports(&self) -> impl Iterator<Item = &GameReport> {
        self.games.iter().filter_map(|l| l.report.as_ref())
    }
}

/// Everything read: the files, the groups in the order first seen, and the
/// failed games of files that had no game to tell their setup by.
#[derive(Debug, Clone)]
pub struct Input {
    pub files: Vec<PathBuf>,
    pub groups: Vec<Group>,
    pub unplaced_failures: Vec<GameLine>,
}

impl Input {
    /// The groups with this setup, model planner first: the columns of one
    /// section of the page.
    pub fn sections(&self) -> Vec<(Setup, Vec<&Group>)> {
        let mut sections: Vec<(Setup, Vec<&Group>)> = Vec::new();
        for g in &self.groups {
            match sections.iter_mut().find(|(s, _)| *s == g.setup) {
                Some((_, gs)) => gs.push(g),
                None => sections.push((g.setup, vec![g])),
            }
        }
        for (_, gs) in &mut sections {
            gs.sort_by_key(|g| g.planner != Planner::Model);
        }
        sections
    }
}

/// Reads sweep files (`sweep --games` or `--episodes`, told apart by their
/// first line as `summarize` does) and groups their lines.
pub fn read(files: &[PathBuf]) -> Result<Input> {
    let mut input = Input {
        files: files.to_vec(),
        groups: Vec::new(),
        unplaced_failures: Vec::new(),
    };
    for f in files {
        if is_game_file(f)? {
            add_games(&mut input, game_sweep::read_game_lines(f)?);
        } else {
            for l in sweep::read_episode_lines(f)? {
                group(&mut input.groups, Setup::of_episode(&l), l.planner)
                    .episodes
                    .push(l);
            }
        }
    }
    let lines: usize = input
        .groups
        .iter()
        .map(|g| g.games.len() + g.episodes.len())
        .sum();
    if lines + input.unplaced_failures.len() == 0 {
        return Err(Error::EmptyInput {
            paths: files.to_vec(),
        });
    }
    Ok(input)
}

fn is_game_file(path: &Path) -> Result<bool> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(text
        .lines()
        .find(|l| !l.trim().is_empty())
        .is_some_and(game_sweep::is_game_line))
}

/// A sweep file is one setup: its failed games (no report to tell the setup
/// by) go with its first game that has one.
fn add_games(input: &mut Input, lines: Vec<GameLine>) {
    let first = lines
        .iter()
        .find_map(|l| l.report.as_ref().map(|r| (Setup::of_game(r), r.planner)));
    for l in lines {
        let key = l
            .report
            .as_ref()
            .map(|r| (Setup::of_game(r), r.planner))
            .or(first);
        match key {
            Some((setup, planner)) => group(&mut input.groups, setup, planner).games.push(l),
            None => input.unplaced_failures.push(l),
        }
    }
}

fn group(groups: &mut Vec<Group>, setup: Setup, planner: Planner) -> &mut Group {
    let k = match groups
        .iter()
        .position(|g| g.setup == setup && g.planner == planner)
    {
        Some(k) => k,
        None => {
            groups.push(Group {
                setup,
                planner,
                games: Vec::new(),
                episodes: Vec::new(),
            });
            groups.len() - 1
        }
    };
    &mut groups[k]
}

/// A hit rate with its 95 % Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate {
    pub hits: usize,
    pub n: usize,
    pub rate: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Rate {
    pub fn of(hits: usize, n: usize) -> Rate {
        let (lo, hi) = wilson(hits, n);
        Rate {
            hits,
            n,
            rate: hits as f64 / n.max(1) as f64,
            lo,
            hi,
        }
    }

    /// "5/8 = 62.5 % (30.6–86.3)": what the page writes.
    pub fn text(&self) -> String {
        if self.n == 0 {
            return "—".to_owned();
        }
        format!(
            "{}/{} = {:.1} % ({:.1}–{:.1})",
            self.hits,
            self.n,
            100.0 * self.rate,
            100.0 * self.lo,
            100.0 * self.hi
        )
    }
}

/// A group's numbers: the game summary of `summarize` and the episode
/// summary of `sweep`, with the per-cup rates the page plots.
#[derive(Debug, Clone)]
pub struct Stats {
    pub games: Option<GameSummary>,
    /// All throws of the games: in any cup counts (the cup is taken away).
    pub game_rate: Rate,
    /// Per target cup, the games' throws at it that landed in a cup.
    pub game_per_cup: Vec<Rate>,
    pub by_throw: Vec<Rate>,
    pub episodes: Option<Summary>,
    /// Per target cup, the episodes at it that hit it (errors count as
    /// misses, as in `sweep`'s summary).
    pub episode_rate: Rate,
    pub episode_per_cup: Vec<Rate>,
}

impl Stats {
    pub fn of(g: &Group) -> Stats {
        let games = (!g.games.is_empty()).then(|| GameSummary::of(&g.games));
        let episodes = (!g.episodes.is_empty()).then(|| Summary::of(&g.episodes));
        let cups = g.setup.layout().map_or(0, |l| l.cup_count());
        Stats {
            game_rate: games
                .as_ref()
                .map_or(Rate::of(0, 0), |s| Rate::of(s.hits, s.throws)),
            game_per_cup: game_per_cup(g.reports(), cups),
            by_throw: games.as_ref().map_or(Vec::new(), |s| {
                s.by_throw_index
                    .iter()
                    .map(|r| Rate::of(r.rate.hits, r.rate.throws))
                    .collect()
            }),
            episode_rate: episodes
                .as_ref()
                .map_or(Rate::of(0, 0), |s| Rate::of(s.hits, s.episodes)),
            episode_per_cup: episodes.as_ref().map_or(Vec::new(), |s| {
                s.per_cup.iter().map(|&(n, h)| Rate::of(h, n)).collect()
            }),
            games,
            episodes,
        }
    }
}

/// Per target cup (at least `cups` of them): the throws at it and those
/// that landed in a cup.
fn game_per_cup<'a>(reports: impl Iterator<Item = &'a GameReport>, cups: usize) -> Vec<Rate> {
    let mut counts = vec![(0, 0); cups];
    for t in reports.flat_map(|r| &r.throw_log) {
        let k = t.world_target();
        if counts.len() <= k {
            counts.resize(k + 1, (0, 0));
        }
        counts[k].0 += 1;
        counts[k].1 += usize::from(t.landed_cup.is_some());
    }
    counts.into_iter().map(|(n, h)| Rate::of(h, n)).collect()
}

/// What became of a throw, for the scatter's colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Landed {
    Target,
    OtherCup,
    Missed,
}

/// A landing relative to its target's rim centre (m): along the table,
/// across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Offset {
    pub target: usize,
    pub dx: f64,
    pub dy: f64,
    pub landed: Landed,
}

/// The group's landings around their targets; throws without a landing or
/// without the target's rim (older lines) are left out.
pub fn offsets(g: &Group) -> Vec<Offset> {
    g.reports()
        .flat_map(|r| &r.throw_log)
        .filter_map(|t| {
            let (p, rim) = (t.landing?, t.target_rim?);
            let landed = match t.landed_cup {
                Some(k) if k == t.world_target() => Landed::Target,
                Some(_) => Landed::OtherCup,
                None => Landed::Missed,
            };
            Some(Offset {
                target: t.world_target(),
                dx: p[0] - rim[0],
                dy: p[1] - rim[1],
                landed,
            })
        })
        .collect()
}
