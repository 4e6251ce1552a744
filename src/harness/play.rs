//! One full episode (`beerpong play`): the world is set up for a seed, the
//! brain calibrates, looks, picks and throws through its body, and the
//! harness follows the released ball and scores it with ground truth.

use crate::brain::throw::Planner;
use crate::brain::timeline::{Cycle, Phase};
use crate::brain::{Brain, BrainLog, Goal};
use crate::error::{Error, Result};
use crate::harness::landing::Descent;
use crate::harness::video::Recorder;
use crate::harness::watch::Watched;
use crate::io::{Body, Command};
use crate::plant::{BallKind, check_cup};
use crate::world::World;
use crate::world::scoring;
use crate::world::uncertainty::WorldDraw;
use nalgebra::Vector3;
use serde::Serialize;
use std::time::Instant;

/// The release as it happened (ground truth, for the report).
#[derive(Debug, Clone, Serialize)]
pub struct Release {
    pub t: f64,
    pub pos: [f64; 3],
    pub vel: [f64; 3],
}

/// One row of the ball's trajectory after release (ground truth).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TrajectoryRow {
    pub t: f64,
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    /// Angular velocity in the world frame (the spin the hand gave it).
    pub omega: [f64; 3],
}

/// The `beerpong play` report.
#[derive(Debug, Clone, Serialize)]
pub struct PlayReport {
    pub seed: u64,
    pub target: usize,
    pub ball: BallKind,
    pub planner: Planner,
    pub hit: bool,
    pub landed_cup: Option<usize>,
    pub miss_m: f64,
    /// The miss split along the throw (the horizontal line from the
    /// release to the rim's centre; + long) and across it (+ to the
    /// thrower's left), m; absent if the ball never came down through the
    /// rims' height.
    pub miss_along_m: Option<f64>,
    pub miss_across_m: Option<f64>,
    pub release: Release,
    pub peak_joint_speed_frac: [f64; 6],
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// Share of the wall time spent inside `mj_step` (world and planning copies).
    pub step_share: f64,
    /// Wall time the world spent stepping (physics and sensors, no brain):
    /// `wall_time_s / world_step_s` is the brain's overhead.
    pub world_step_s: f64,
    /// Wall time the world's camera spent making the images the brain
    /// asked for (rendering and noise: part of the brain's overhead, the
    /// share a GPU or a real camera would take).
    pub imaging_s: f64,
    /// The robot's time (simulated s) from its look at the table to the
    /// release, by phase; and before it, the latency test and calibration.
    pub cycle_s: Option<Cycle>,
    pub setup_s: f64,
    /// Planning: rollouts used and the miss they predicted (m).
    pub rollouts: usize,
    pub predicted_miss_m: f64,
    /// The point the throw was aimed at, where the brain expected an
    /// on-time hand's ball to come down through the rim's height: the rim
    /// centre it believed, moved past it into the clean window and, before
    /// any let-go was read, by the landings' mean over the hand's cycle
    /// (`brain::throw`). Absent if it did not throw.
    pub aimed_m: Option<[f64; 3]>,
    /// The world's parameters drawn for this episode (absent when nominal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<WorldDraw>,
    #[serde(skip)]
    pub trajectory: Vec<TrajectoryRow>,
    /// The planned path from the let-go, a point a millisecond: the chosen
    /// rollout's, then the flight model's (see `brain::planned_path`).
    #[serde(skip)]
    pub planned_path: Vec<Vector3<f64>>,
    /// The ball's spin at the let-go in the chosen rollout (rad/s).
    #[serde(skip)]
    pub planned_spin: Option<Vector3<f64>>,
}

impl PlayReport {
    /// The one-line text report of `beerpong play`.
    pub fn to_text(&self) -> String {
        let landed = self
            .landed_cup
            .map_or("no cup".to_owned(), |k| format!("cup {k}"));
        format!(
            "seed {} ({:?} ball, {:?} planner): target cup {}, {} ({landed}), miss {:.1} mm; released at t = {:.3} s at {:.2} m/s; peak joint speed {:.0} % of its limit; {:.2} s simulated in {:.2} s\n",
            self.seed,
            self.ball,
            self.planner,
            self.target,
            if self.hit { "HIT" } else { "miss" },
            self.miss_m * 1e3,
            self.release.t,
            Vector3::from(self.release.vel).norm(),
            100.0 * self.peak_joint_speed_frac.iter().cloned().fold(0.0, f64::max),
            self.sim_time_s,
            self.wall_time_s
        )
    }
}

/// Writes the trajectory as CSV: `t,x,y,z,vx,vy,vz` (the ball's centre and
/// velocity, world frame) followed by `wx,wy,wz` (its angular velocity).
pub fn write_trajectory_csv(path: &std::path::Path, rows: &[TrajectoryRow]) -> Result<()> {
    let mut text = String::from("t,x,y,z,vx,vy,vz,wx,wy,wz\n");
    for r in rows {
        text.push_str(&format!("{:.6}", r.t));
        for v in r.pos.iter().chain(&r.vel).chain(&r.omega) {
            text.push_str(&format!(",{v:.17e}"));
        }
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a trajectory CSV written by [`write_trajectory_csv`].
pub fn read_trajectory_csv(path: &std::path::Path) -> Result<Vec<TrajectoryRow>> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |line: usize| Error::Parse {
        path: path.to_path_buf(),
        line,
        message: "malformed trajectory row: need t,x,y,z,vx,vy,vz[,wx,wy,wz] as numbers".into(),
    };
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| bad(n + 1))?;
            if v.len() < 7 {
                return Err(bad(n + 1));
            }
            let w = if v.len() >= 10 {
                [v[7], v[8], v[9]]
            } else {
                [0.0; 3]
            };
            Ok(TrajectoryRow {
                t: v[0],
                pos: [v[1], v[2], v[3]],
                vel: [v[4], v[5], v[6]],
                omega: w,
            })
        })
        .collect()
}

/// Target cup for a seed when none is given, in a rack of `cups`: every
/// cup equally often.
pub fn default_target(seed: u64, cups: usize) -> usize {
    (seed % cups.max(1) as u64) as usize
}

/// Plays episode `seed` with `brain` aiming at `target`; `recorder`
/// captures video frames if given.
pub fn play(
    world: &mut World,
    brain: &mut dyn Brain,
    planner: Planner,
    seed: u64,
    target: usize,
    recorder: Option<Recorder>,
) -> Result<PlayReport> {
    check_cup(target, world.truth().ids.cups.len())?;
    let wall = Instant::now();
    let step0 = crate::mujoco::step_seconds_on_this_thread();
    let world_step0 = world.stepping_seconds();
    let imaging0 = world.imaging_seconds();
    world.set_up(seed)?;
    let mut watched = Watched::new(world, recorder);
    let log = brain.run(&mut watched, Goal::Throw { cup: target })?;
    if !watched.ever_held() {
        return Err(Error::GraspFailed);
    }
    follow_the_ball(&mut watched)?;
    let (world, flight, recorder) = watched.finish();
    if let Some(r) = recorder {
        r.finish()?;
    }
    let score = score(world, target, &flight);
    let elapsed = wall.elapsed().as_secs_f64();
    Ok(PlayReport {
        seed,
        target,
        ball: world.ball_kind(),
        planner,
        hit: score.landed == Some(target),
        landed_cup: score.landed,
        miss_m: score.miss,
        miss_along_m: score.along_across.map(|m| m[0]),
        miss_across_m: score.along_across.map(|m| m[1]),
        release: release_of(&flight, &log),
        peak_joint_speed_frac: log.tracking.peak_speed_fraction,
        sim_time_s: world.truth().sim.time(),
        wall_time_s: elapsed,
        step_share: (crate::mujoco::step_seconds_on_this_thread() - step0) / elapsed,
        world_step_s: world.stepping_seconds() - world_step0,
        imaging_s: world.imaging_seconds() - imaging0,
        cycle_s: log
            .release_time
            .and_then(|t| Cycle::pick_to_release(&log.timeline, t)),
        setup_s: Cycle::within(&log.timeline, 0.0, f64::INFINITY)
            .parts
            .get(&Phase::Setup)
            .copied()
            .unwrap_or(0.0),
        rollouts: log.throw.as_ref().map_or(0, |t| t.rollouts),
        predicted_miss_m: log.throw.as_ref().map_or(f64::NAN, |t| t.predicted_miss),
        aimed_m: log.throw.as_ref().map(|t| t.aim_point.into()),
        world: world.drawn().cloned(),
        trajectory: flight,
        planned_spin: log
            .throw
            .as_ref()
            .and_then(|t| t.imagined.as_ref())
            .map(|f| f.spin),
        planned_path: log.planned_path,
    })
}

/// After the brain is done: the arm holds still while the ball flies, until
/// a cup holds it for good ([`scoring::cup_holding`]), it rests (0.3 s
/// below 1 cm/s), falls off the table or 5 s pass.
fn follow_the_ball(watched: &mut Watched) -> Result<()> {
    let hold = Command::hold(crate::brain::runner::FINGERS_OPEN);
    let mut still = 0usize;
    for _ in 0..(5.0 / watched.period()) as usize {
        watched.send(&hold)?;
        let Some(row) = watched.flight().last().copied() else {
            continue;
        };
        still = if Vector3::from(row.vel).norm() < 0.01 {
            still + 1
        } else {
            0
        };
        let held = watched
            .released()
            .and_then(|ball| scoring::cup_holding(watched.world().truth(), ball));
        if still > 300 || row.pos[2] < -0.7 || held.is_some() {
            break;
        }
    }
    Ok(())
}

struct Score {
    landed: Option<usize>,
    miss: f64,
    /// The crossing's miss along the throw and across it (m).
    along_across: Option<[f64; 2]>,
}

/// Where the ball came to rest, and its miss at the target's rim height:
/// where its free flight came down through it, as a game's referee has it
/// ([`Descent`]: a rim touched on the way down does not move the landing);
/// the rest position if it never came down through it.
fn score(world: &World, target: usize, flight: &[TrajectoryRow]) -> Score {
    let scene = world.truth();
    let rim = scene.sim.site_pose(scene.ids.cups[target].rim).translation.vector;
    let mut descent = Descent::new(scene.sim.model().options().gravity.into());
    for w in flight.windows(2) {
        descent.note(&w[0].pos.into(), &w[1].pos.into(), rim.z, w[1].t - w[0].t);
    }
    let rest = flight.last().map(|r| Vector3::from(r.pos));
    let landed = rest.and_then(|p| scoring::cup_containing(scene, &p));
    let miss = match (descent.crossing(), rest) {
        (Some([x, y]), _) => (x - rim.x).hypot(y - rim.y),
        (None, Some(p)) => (p - rim).xy().norm(),
        (None, None) => f64::INFINITY,
    };
    let along_across = descent
        .crossing()
        .zip(flight.first())
        .map(|([x, y], release)| along_and_across([x - rim.x, y - rim.y], release.pos, &rim));
    Score {
        landed,
        miss,
        along_across,
    }
}

/// A horizontal miss `d` (m) split along the throw from `release` to `rim`
/// (+ long) and across it (+ left).
fn along_and_across(d: [f64; 2], release: [f64; 3], rim: &Vector3<f64>) -> [f64; 2] {
    let (ax, ay) = (rim.x - release[0], rim.y - release[1]);
    let n = ax.hypot(ay);
    let (ux, uy) = (ax / n, ay / n);
    [d[0] * ux + d[1] * uy, -d[0] * uy + d[1] * ux]
}

/// The release as it happened: the flight's first row is the release step.
fn release_of(flight: &[TrajectoryRow], log: &BrainLog) -> Release {
    match flight.first() {
        Some(row) => Release {
            t: row.t,
            pos: row.pos,
            vel: row.vel,
        },
        None => Release {
            t: log.release_time.unwrap_or(f64::NAN),
            pos: [0.0; 3],
            vel: [0.0; 3],
        },
    }
}

/// Plays episode `seed` with a fresh stock [`Player`](crate::brain::Player)
/// for `planner` (no video).
pub fn episode(world: &mut World, planner: Planner, seed: u64, target: usize) -> Result<PlayReport> {
    let mut brain = crate::brain::player(world.ball_kind(), world.truth().layout, planner)?;
    play(world, brain.as_mut(), planner, seed, target, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_miss_is_split_along_the_throw_and_across_it() {
        // Thrown along +y from the origin: 3 cm past the rim is long, 1 cm
        // towards -x is the thrower's left.
        let rim = Vector3::new(0.0, 2.0, 0.1);
        let [along, across] = along_and_across([-0.01, 0.03], [0.0, 0.0, 0.7], &rim);
        assert!((along - 0.03).abs() < 1e-12, "{along}");
        assert!((across - 0.01).abs() < 1e-12, "{across}");
        // Short and to the right, thrown along +x.
        let rim = Vector3::new(1.5, 0.0, 0.1);
        let [along, across] = along_and_across([-0.02, -0.005], [0.0, 0.0, 0.7], &rim);
        assert!((along + 0.02).abs() < 1e-12, "{along}");
        assert!((across + 0.005).abs() < 1e-12, "{across}");
    }
}
