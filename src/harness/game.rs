//! `beerpong game`: a whole game in one world. The brain plays through a
//! [`Referee`], the world's side of the table between throws: it follows
//! each released ball (ground truth) until it settles, has a hit cup taken
//! away, re-racks the cups left at the counts agreed ([`Reracks`]), and has
//! the ball boy put the ball back on the robot's side.

use crate::brain::game::{RerackSeen, ThrowRecord};
use crate::brain::observe::SeenFlight;
use crate::brain::throw::Planner;
use crate::brain::timeline::Cycle;
use crate::brain::{Brain, Goal};
use crate::error::Result;
use crate::harness::landing::Descent;
use crate::harness::video::Recorder;
use crate::io::{Body, Command, Observation, Window};
use crate::layout::Layout;
use crate::plant::BallKind;
use crate::world::World;
use crate::world::rerack::Reracks;
use crate::world::scoring;
use image::RgbImage;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A ball settles once it has moved slower than this for `SETTLE_S`.
const SETTLE_SPEED: f64 = 0.02;
pub const SETTLE_S: f64 = 0.3;
/// A ball still moving this long after its release is returned anyway.
const GIVE_UP_S: f64 = 4.0;
/// A ball below this height (m) has fallen off the table: it is returned
/// at once (the video need not follow it to the floor).
pub const FALLEN_Z: f64 = -0.5;

/// How long (s) a ball that moved from `before` to `p` in `dt` has been
/// still, having been still for `still` before: it settles at
/// [`SETTLE_S`].
pub fn still_for(still: f64, before: &Vector3<f64>, p: &Vector3<f64>, dt: f64) -> f64 {
    if (p - before).norm() / dt < SETTLE_SPEED {
        still + dt
    } else {
        0.0
    }
}

/// What became of one released ball (ground truth).
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// Simulated time of the release.
    pub t: f64,
    /// The cup it came to rest in.
    pub landed_cup: Option<usize>,
    /// Where its free flight came down through a cup rim's height (x, y).
    /// A ball that touches something first, coming down within
    /// [`crate::harness::landing::RIM_BAND`] above that height (a rim's top, a cup's wall), is
    /// followed on from its last free step as it would have flown: the
    /// touch deflects it, and where the deflected ball later came down
    /// (rolled over the rim, 2–5 cm on) is not where it was thrown.
    pub crossing: Option<[f64; 2]>,
    /// Every cup's rim centre at the release (taken cups included).
    #[serde(skip)]
    rims: Vec<Vector3<f64>>,
    /// The flight followed down to the rims' height.
    #[serde(skip)]
    descent: Descent,
}

/// A re-rack of a game (ground truth).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RerackLine {
    /// Throws before it: it followed the ball of this throw (1 = the first).
    pub after_throw: usize,
    /// The cups re-racked (as many as were left).
    pub cups: usize,
    /// Which of the world's cups they were, in the formation's order.
    pub moved: Vec<usize>,
    /// Where their rims' centres stood after it (x, y), in the same order.
    pub rims: Vec<[f64; 2]>,
    /// Simulated time of the re-rack (s).
    pub t: f64,
}

impl Outcome {
    /// One step of the ball from `before` to `p`, `dt` seconds: where its
    /// free flight comes down through the rims' height `rim_z`.
    fn note_descent(&mut self, before: &Vector3<f64>, p: &Vector3<f64>, rim_z: f64, dt: f64) {
        self.descent.note(before, p, rim_z, dt);
        self.crossing = self.descent.crossing();
    }

    /// For the video: "in cup 4", "missed: 23 mm off cup 5" (from the
    /// nearest cup standing at the release), "missed".
    fn result(&self) -> String {
        if let Some(k) = self.landed_cup {
            return format!("in cup {k}");
        }
        let nearest = self.crossing.and_then(|[x, y]| {
            self.rims
                .iter()
                .enumerate()
                .filter(|(_, r)| r.z > FALLEN_Z)
                .map(|(k, r)| (k, (r.x - x).hypot(r.y - y)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
        });
        match nearest {
            Some((k, d)) => format!("missed: {:.0} mm off cup {k}", d * 1e3),
            None => "missed".to_owned(),
        }
    }
}

/// The world's side of the table during a game.
pub struct Referee<'w> {
    world: &'w mut World,
    recorder: Option<Recorder>,
    seed: u64,
    reracks: Reracks,
    /// The game's most throws (for the caption).
    max_throws: usize,
    held: Option<usize>,
    /// The ball in the air or rolling, its release time, its last position
    /// and how long it has been still.
    loose: Option<(usize, f64, Vector3<f64>, f64)>,
    outcomes: Vec<Outcome>,
    /// The re-racks so far (`after_throw` is filled in by [`game`]).
    reracked: Vec<RerackLine>,
    /// The last settled throw's number and result, for the video's caption.
    last: Option<(usize, String)>,
}

impl<'w> Referee<'w> {
    pub fn new(
        world: &'w mut World,
        seed: u64,
        reracks: Reracks,
        max_throws: usize,
        recorder: Option<Recorder>,
    ) -> Referee<'w> {
        let held = world.held_ball();
        let mut r = Referee {
            world,
            recorder,
            seed,
            reracks,
            max_throws,
            held,
            loose: None,
            outcomes: Vec::new(),
            reracked: Vec::new(),
            last: None,
        };
        r.update_caption();
        r
    }

    /// The video's caption: the throw under way (the last one once all are
    /// spent), the cups left and the last result.
    fn update_caption(&mut self) {
        let Some(r) = &mut self.recorder else {
            return;
        };
        let throws = self.outcomes.len();
        let cups = self.world.cups_left().len();
        let under_way = (throws + usize::from(self.loose.is_none())).min(self.max_throws);
        let mut lines = vec![
            if cups == 0 {
                format!("cleared in {throws} throws")
            } else {
                format!("throw {under_way} of {}", self.max_throws)
            },
            format!("{cups} {} left", if cups == 1 { "cup" } else { "cups" }),
        ];
        if let Some((n, result)) = &self.last {
            lines.push(format!("throw {n} \u{2014} {result}"));
        }
        r.set_caption(lines);
    }

    /// What the camera follows: the ball in the air or rolling, else the
    /// one in the hand (ground truth; the video is the harness's).
    fn followed(&self) -> Option<Vector3<f64>> {
        let ball = self.loose.map(|l| l.0).or(self.held)?;
        Some(self.world.truth().true_ball_position(ball))
    }

    fn after_step(&mut self) -> Result<()> {
        let held = self.world.held_ball();
        if let (Some(ball), None) = (self.held, held) {
            let t = self.world.truth().sim.time();
            let rims = self.rims();
            let p = self.world.truth().true_ball_position(ball);
            self.loose = Some((ball, t, p, 0.0));
            self.outcomes.push(Outcome {
                t,
                landed_cup: None,
                crossing: None,
                rims,
                descent: Descent::new(self.world.truth().sim.model().options().gravity.into()),
            });
            self.update_caption();
        }
        self.held = held;
        if let Some(loose) = self.loose {
            self.follow(loose)?;
        }
        let target = self.followed();
        if let Some(r) = &mut self.recorder {
            r.follow(target);
            r.capture(self.world.truth())?;
        }
        Ok(())
    }

    fn rims(&self) -> Vec<Vector3<f64>> {
        let s = self.world.truth();
        s.ids
            .cups
            .iter()
            .map(|c| s.sim.site_pose(c.rim).translation.vector)
            .collect()
    }

    /// One step of a loose ball: the crossing of the rims' height, and once
    /// it settles (or falls off, or takes too long), the cup and the return.
    fn follow(&mut self, (ball, t0, before, still): (usize, f64, Vector3<f64>, f64)) -> Result<()> {
        let scene = self.world.truth();
        let (p, t, dt) = (
            scene.true_ball_position(ball),
            scene.sim.time(),
            scene.sim.model().timestep(),
        );
        let outcome = self.outcomes.last_mut().expect("a loose ball was released");
        let rim_z = outcome.rims.iter().map(|r| r.z).fold(0.0, f64::max);
        outcome.note_descent(&before, &p, rim_z, dt);
        let still = still_for(still, &before, &p, dt);
        let done = still >= SETTLE_S || p.z < FALLEN_Z || t - t0 > GIVE_UP_S;
        if !done {
            self.loose = Some((ball, t0, p, still));
            return Ok(());
        }
        let landed = scoring::cup_containing(scene, &p);
        outcome.landed_cup = landed;
        let result = outcome.result();
        if let Some(k) = landed {
            self.world.take_away_cup(k)?;
            self.rerack_if_agreed()?;
        }
        let n = self.outcomes.len();
        self.last = Some((n, result));
        self.world.return_ball(ball, self.seed, n as u64)?;
        self.loose = None;
        self.update_caption();
        Ok(())
    }

    /// Re-racks the cups left if their count is one agreed (each count is
    /// reached once: only a hit lowers it).
    fn rerack_if_agreed(&mut self) -> Result<()> {
        let moved = self.world.cups_left();
        if !self.reracks.at(moved.len()) {
            return Ok(());
        }
        let index = self.reracked.len() as u64;
        if self.world.rerack(self.seed, index)?.is_some() {
            // Where the cups stand now, read back from the simulation.
            let all = self.rims();
            let rims: Vec<[f64; 2]> = moved.iter().map(|&k| [all[k].x, all[k].y]).collect();
            log::info!("re-racked {} cups: {rims:?}", moved.len());
            self.reracked.push(RerackLine {
                after_throw: 0,
                cups: moved.len(),
                moved,
                rims,
                t: self.world.truth().sim.time(),
            });
        }
        Ok(())
    }
}

impl Body for Referee<'_> {
    fn period(&self) -> f64 {
        self.world.period()
    }

    fn observe(&self) -> Observation {
        self.world.observe()
    }

    fn send(&mut self, command: &Command) -> Result<()> {
        self.world.send(command)?;
        self.after_step()
    }

    fn capture_window(&mut self, width: u32, height: u32, window: Window) -> Result<RgbImage> {
        self.world.capture_window(width, height, window)
    }
}

/// One throw of a game report. Cup indices are the world's (its cups
/// `cup0`, `cup1`, ...), except `target`, the brain's own name.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ThrowLine {
    /// The brain's name for the cup it aimed at: its numbering of the rack
    /// as it sees it, which a re-rack changes; not a world cup index (that
    /// is `target_cup`).
    pub target: usize,
    /// The world's cup nearest the rim centre the brain believed it aimed
    /// at, of those on the table at the release (null: no ball was
    /// released, or no cup stood).
    #[serde(default)]
    pub target_cup: Option<usize>,
    /// Horizontal distance (m) from the rim centre the brain believed to
    /// `target_cup`'s true one: how well it saw where the cup was.
    #[serde(default)]
    pub belief_error_m: Option<f64>,
    pub landed_cup: Option<usize>,
    /// Horizontal distance from `target_cup`'s true rim centre where the
    /// ball came down through the rims' height (null: it never did, or the
    /// hand threw nothing).
    pub miss_m: Option<f64>,
    /// Where the robot's camera saw it pass the rim's height.
    pub observed_landing: Option<[f64; 2]>,
    /// How the camera saw the flight: frames, those kept as free flight,
    /// the fit's RMS error (px) and drag factor.
    #[serde(default)]
    pub observed_fit: Option<SeenFlight>,
    /// Where it truly did (ground truth).
    pub landing: Option<[f64; 2]>,
    /// Which joints swung (null: the hand threw nothing).
    #[serde(default)]
    pub swing: Option<crate::brain::throw::SwingKind>,
    /// The robot's time (simulated s) from its look at the table to the
    /// release, by phase.
    #[serde(default)]
    pub cycle_s: Option<Cycle>,
    /// From the last throw's release to this one's, by phase (the ball
    /// boy's wait included; none for the first throw).
    #[serde(default)]
    pub since_last_release_s: Option<Cycle>,
    /// The target's true rim centre (x, y) at the release: what `landing`
    /// and `miss_m` are measured from, so a report can draw the landings
    /// around the cup (null in lines written before it was recorded).
    #[serde(default)]
    pub target_rim: Option<[f64; 2]>,
}

impl ThrowLine {
    /// The world's cup it aimed at: `target_cup`, or in lines written
    /// before that was recorded (no re-racks then), `target`.
    pub fn world_target(&self) -> usize {
        self.target_cup.unwrap_or(self.target)
    }
}

/// The `beerpong game` report.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GameReport {
    pub seed: u64,
    pub rack: crate::layout::Rack,
    pub table: crate::layout::Table,
    pub ball: BallKind,
    pub planner: Planner,
    pub world: Option<crate::world::uncertainty::WorldDraw>,
    pub throws: usize,
    pub hits: usize,
    pub cleared: bool,
    pub cups_left: usize,
    pub throws_to_clear: Option<usize>,
    pub throw_log: Vec<ThrowLine>,
    /// The re-racks the game had (none in a line from before re-racks).
    #[serde(default)]
    pub reracks: Vec<RerackLine>,
    /// The re-racks the robot saw, as it logged them (the rims as it
    /// named them afresh).
    #[serde(default)]
    pub reracks_seen: Vec<RerackSeen>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
}

impl GameReport {
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "game {} ({:?} ball, {:?} table, {:?} rack, {:?} planner): {} of {} throws hit, {} cups left{}\n",
            self.seed,
            self.ball,
            self.table,
            self.rack,
            self.planner,
            self.hits,
            self.throws,
            self.cups_left,
            self.throws_to_clear
                .map_or(String::new(), |n| format!(", cleared in {n} throws"))
        );
        for (i, t) in self.throw_log.iter().enumerate() {
            let landed = t
                .landed_cup
                .map_or("missed".to_owned(), |k| format!("in cup {k}"));
            let miss = t.miss_m.map_or("-".to_owned(), |m| format!("{:.1} mm", m * 1e3));
            let at = match t.target_cup {
                Some(c) if c != t.target => format!("cup {c} (the robot's {})", t.target),
                _ => format!("cup {}", t.target),
            };
            s.push_str(&format!("  throw {}: at {at}, {landed}, miss {miss}\n", i + 1));
            for r in self.reracks.iter().filter(|r| r.after_throw == i + 1) {
                s.push_str(&format!("  re-racked the {} cups left\n", r.cups));
            }
        }
        s.push_str(&format!(
            "{:.1} s simulated in {:.1} s\n",
            self.sim_time_s, self.wall_time_s
        ));
        s
    }
}

/// Simulated time a game may take: a throw takes about 10 s (look, pick,
/// swing, watch, wait), the calibration about 7 s.
pub fn time_limit_s(max_throws: usize) -> f64 {
    60.0 + 20.0 * max_throws as f64
}

/// Plays game `seed` on `world` with `brain`: at most `max_throws` throws,
/// the cups re-racked at the counts of `reracks`.
pub fn game(
    world: &mut World,
    brain: &mut dyn Brain,
    planner: Planner,
    seed: u64,
    max_throws: usize,
    reracks: &Reracks,
    recorder: Option<Recorder>,
) -> Result<GameReport> {
    let rules = GameRules {
        max_throws,
        reracks,
        calls: &[],
    };
    called_game(world, brain, planner, seed, rules, recorder)
}

/// How a game is played: its throws, re-racks and called shots.
#[derive(Debug, Clone, Copy)]
pub struct GameRules<'a> {
    pub max_throws: usize,
    pub reracks: &'a Reracks,
    /// The first throws' calls (see [`Goal::Game`]).
    pub calls: &'a [String],
}

/// [`game`] with the first throws called.
pub fn called_game(
    world: &mut World,
    brain: &mut dyn Brain,
    planner: Planner,
    seed: u64,
    rules: GameRules,
    recorder: Option<Recorder>,
) -> Result<GameReport> {
    let GameRules {
        max_throws,
        reracks,
        calls,
    } = rules;
    let calls = calls.to_vec();
    let wall = Instant::now();
    world.set_up(seed)?;
    world.set_time_limit(time_limit_s(max_throws));
    let mut referee = Referee::new(world, seed, reracks.clone(), max_throws, recorder);
    let run = brain.run(&mut referee, Goal::Game { max_throws, calls });
    let Referee {
        world,
        recorder,
        outcomes,
        reracked,
        ..
    } = referee;
    world.set_time_limit(crate::world::EPISODE_LIMIT_S);
    let log = run?;
    if let Some(r) = recorder {
        r.finish()?;
    }
    let mut throw_log: Vec<ThrowLine> = log.throws.iter().map(|t| line(t, &outcomes)).collect();
    let mut last_release = None;
    for (line, t) in throw_log.iter_mut().zip(&log.throws) {
        line.cycle_s = Cycle::pick_to_release(&log.timeline, t.release_time);
        line.since_last_release_s =
            last_release.map(|from| Cycle::within(&log.timeline, from, t.release_time));
        last_release = Some(t.release_time);
    }
    let reracks = reracked
        .into_iter()
        .map(|r| RerackLine {
            after_throw: log.throws.iter().filter(|t| t.release_time < r.t).count(),
            ..r
        })
        .collect();
    let hits = throw_log.iter().filter(|t| t.landed_cup.is_some()).count();
    let cups_left = world.cups_left().len();
    let cleared = cups_left == 0;
    let layout: Layout = world.truth().layout;
    Ok(GameReport {
        seed,
        rack: layout.rack,
        table: layout.table,
        ball: world.ball_kind(),
        planner,
        world: world.drawn().cloned(),
        throws: throw_log.len(),
        hits,
        cleared,
        cups_left,
        throws_to_clear: cleared.then_some(throw_log.len()),
        throw_log,
        reracks,
        reracks_seen: log.reracks_seen.clone(),
        sim_time_s: world.truth().sim.time(),
        wall_time_s: wall.elapsed().as_secs_f64(),
    })
}

/// A throw as the robot logged it, with what became of the ball released
/// nearest its planned release (within 0.5 s; none: the hand threw
/// nothing). The brain's target is a name of its own (a re-rack renames
/// the cups), so the cup it aimed at is the world's cup nearest the rim it
/// believed, and the miss is measured from that cup's true rim.
fn line(t: &ThrowRecord, outcomes: &[Outcome]) -> ThrowLine {
    let o = outcomes
        .iter()
        .filter(|o| (o.t - t.release_time).abs() < 0.5)
        .min_by(|a, b| {
            (a.t - t.release_time)
                .abs()
                .total_cmp(&(b.t - t.release_time).abs())
        });
    let believed = Vector3::from(t.rim);
    let aimed_at = o.and_then(|o| nearest_cup(&o.rims, &believed));
    let rim = |o: &Outcome| aimed_at.map(|k| o.rims[k]);
    let miss = o.and_then(|o| {
        let (rim, c) = (rim(o)?, o.crossing?);
        Some((c[0] - rim.x).hypot(c[1] - rim.y))
    });
    ThrowLine {
        target: t.target,
        target_cup: aimed_at,
        belief_error_m: o.and_then(rim).map(|r| (r - believed).xy().norm()),
        landed_cup: o.and_then(|o| o.landed_cup),
        miss_m: miss,
        observed_landing: t.observed,
        observed_fit: t.seen,
        landing: o.and_then(|o| o.crossing),
        swing: Some(t.swing),
        target_rim: o.and_then(rim).map(|r| [r.x, r.y]),
        cycle_s: None,
        since_last_release_s: None,
    }
}

/// The cup of `rims` (true rim centres) nearest `p`, of those on the table
/// (a cup taken away lies far below it).
fn nearest_cup(rims: &[Vector3<f64>], p: &Vector3<f64>) -> Option<usize> {
    (0..rims.len())
        .filter(|&k| rims[k].z > -1.0)
        .min_by(|&a, &b| (rims[a] - p).xy().norm().total_cmp(&(rims[b] - p).xy().norm()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(landed_cup: Option<usize>, crossing: Option<[f64; 2]>) -> Outcome {
        Outcome {
            t: 0.0,
            landed_cup,
            crossing,
            // Cup 1 taken away (under the floor) before this throw.
            rims: vec![
                Vector3::new(1.5, 0.0, 0.11),
                Vector3::new(1.58, 0.0, -4.89),
                Vector3::new(1.58, 0.09, 0.11),
            ],
            descent: Descent::new(G),
        }
    }

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    #[test]
    fn a_result_names_the_cup_or_how_far_off_the_nearest_standing_cup_it_came_down() {
        assert_eq!(outcome(Some(2), Some([1.58, 0.09])).result(), "in cup 2");
        assert_eq!(
            outcome(None, Some([1.6, 0.0])).result(),
            "missed: 92 mm off cup 2"
        );
        assert_eq!(
            outcome(None, Some([1.45, 0.0])).result(),
            "missed: 50 mm off cup 0"
        );
        assert_eq!(outcome(None, None).result(), "missed");
    }
}
