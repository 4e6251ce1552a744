//! `beerpong pick` and `pick-eval`: the brain picks a ball up, the harness
//! scores it with ground truth (where the ball was, whether it rose with the
//! hand and stayed there).

use crate::brain::kinematics::{self, Joints};
use crate::brain::pick::PickConfig;
use crate::brain::{Brain, Goal};
use crate::error::{Error, Result};
use crate::harness::video::Recorder;
use crate::harness::watch::Watched;
use crate::io::Body;
use crate::plant::{BallKind, NUM_BALLS};
use crate::world::World;
use nalgebra::Vector3;
use serde::Serialize;
use std::time::Instant;

/// A grasped ball is at least this far (m) above where it lay once lifted
/// (the brain lifts 8 cm).
pub const MIN_LIFT: f64 = 0.05;

/// The result of `beerpong pick`.
#[derive(Debug, Clone, Serialize)]
pub struct PickReport {
    pub seed: u64,
    /// The world's parameters drawn for this episode (absent when nominal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<crate::world::uncertainty::WorldDraw>,
    /// Ground truth of the ball that was targeted (for the report only).
    pub ball_true: [f64; 3],
    pub ball_detected: [f64; 3],
    pub grasped: bool,
    /// How far the ball rose with the hand (m).
    pub lift_m: f64,
    /// Grip point's distance from its planned position at the grasp (mm).
    pub ee_error_mm: f64,
    pub peak_joint_speed_frac: Joints,
    pub peak_tracking_error_rad: f64,
    pub peak_joint_torque_frac: Joints,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
}

impl PickReport {
    /// Highest joint speed of the pick, as a fraction of its joint's limit.
    pub fn peak_speed_frac(&self) -> f64 {
        self.peak_joint_speed_frac.iter().cloned().fold(0.0, f64::max)
    }

    /// The one-line text report of `beerpong pick`.
    pub fn to_text(&self) -> String {
        format!(
            "seed {}: ball at ({:.4}, {:.4}) detected at ({:.4}, {:.4}); grasped {}, lifted {:.3} m, grip error {:.2} mm, peak speed {:.0} % of limit, peak tracking error {:.4} rad, {:.2} s simulated in {:.2} s\n",
            self.seed,
            self.ball_true[0],
            self.ball_true[1],
            self.ball_detected[0],
            self.ball_detected[1],
            self.grasped,
            self.lift_m,
            self.ee_error_mm,
            100.0 * self.peak_speed_frac(),
            self.peak_tracking_error_rad,
            self.sim_time_s,
            self.wall_time_s
        )
    }
}

/// Pick success over many seeds (`beerpong pick-eval`). The fields are in
/// alphabetical order, as the JSON has always had them.
#[derive(Debug, Clone, Serialize)]
pub struct PickEvalSummary {
    pub ball: BallKind,
    /// One line per seed that failed: not grasped, or an error.
    pub failures: Vec<String>,
    pub grasped: u64,
    pub seeds: u64,
    pub success_rate: f64,
    pub worst_ee_error_mm: f64,
    pub worst_peak_speed_frac: f64,
    pub worst_tracking_error_rad: f64,
}

impl PickEvalSummary {
    /// Aggregates the outcome of each seed's pick.
    pub fn of(ball: BallKind, outcomes: &[(u64, Result<PickReport>)]) -> PickEvalSummary {
        let mut s = PickEvalSummary {
            ball,
            failures: Vec::new(),
            grasped: 0,
            seeds: outcomes.len() as u64,
            success_rate: 0.0,
            worst_ee_error_mm: 0.0,
            worst_peak_speed_frac: 0.0,
            worst_tracking_error_rad: 0.0,
        };
        for (seed, outcome) in outcomes {
            match outcome {
                Ok(r) => {
                    if r.grasped {
                        s.grasped += 1;
                    } else {
                        s.failures
                            .push(format!("seed {seed}: not grasped (lift {:.3} m)", r.lift_m));
                    }
                    s.worst_peak_speed_frac = s.worst_peak_speed_frac.max(r.peak_speed_frac());
                    s.worst_tracking_error_rad = s.worst_tracking_error_rad.max(r.peak_tracking_error_rad);
                    s.worst_ee_error_mm = s.worst_ee_error_mm.max(r.ee_error_mm);
                }
                Err(e) => s.failures.push(format!("seed {seed}: {e}")),
            }
        }
        s.success_rate = s.grasped as f64 / s.seeds as f64;
        s
    }

    /// The text report: a summary line, then one line per failure.
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "{:?} ball: {}/{} picks grasped ({:.1} %); worst peak joint speed {:.0} % of its limit, worst tracking error {:.4} rad, worst grip error {:.2} mm\n",
            self.ball,
            self.grasped,
            self.seeds,
            100.0 * self.success_rate,
            100.0 * self.worst_peak_speed_frac,
            self.worst_tracking_error_rad,
            self.worst_ee_error_mm
        );
        for f in &self.failures {
            text.push_str(&format!("  {f}\n"));
        }
        text
    }
}

/// Picks for each seed of `seeds` in one world; `on_done` sees each seed.
pub fn pick_eval(
    world: &mut World,
    brain: &mut dyn Brain,
    seeds: std::ops::Range<u64>,
    cfg: &PickConfig,
    on_done: &mut dyn FnMut(u64),
) -> PickEvalSummary {
    let outcomes: Vec<_> = seeds
        .map(|seed| {
            let r = run_pick(world, brain, seed, cfg, None);
            on_done(seed);
            (seed, r)
        })
        .collect();
    PickEvalSummary::of(world.ball_kind(), &outcomes)
}

/// `beerpong pick`: set up the world for `seed`, let the brain pick, hold
/// the arm still for `cfg.hold_time` and score it with ground truth.
pub fn run_pick(
    world: &mut World,
    brain: &mut dyn Brain,
    seed: u64,
    cfg: &PickConfig,
    recorder: Option<Recorder>,
) -> Result<PickReport> {
    let wall = Instant::now();
    let start = world.set_up(seed)?;
    let mut watched = Watched::new(world, recorder);
    let log = brain.run(&mut watched, Goal::Pick)?;
    let plan = log.pick.ok_or(Error::NoBallDetected)?;
    let ee_error = watched.grasp_grip().map_or(f64::NAN, |g| {
        (g - kinematics::grip_position(&plan.grasp)).norm() * 1e3
    });
    let held = watched.world().held_ball();
    let truth = |w: &Watched, i: usize| w.world().truth().true_ball_position(i);
    let ball = held.unwrap_or_else(|| {
        (0..NUM_BALLS)
            .min_by(|&a, &b| {
                let (da, db) = (truth(&watched, a) - plan.target, truth(&watched, b) - plan.target);
                da.norm().total_cmp(&db.norm())
            })
            .unwrap_or(0)
    });
    let lift = truth(&watched, ball).z - start[ball].z;
    // Held, well off the table (a ball merely pushed stays on it), and not
    // slipping in the hand.
    let max_slip = hold_still(&mut watched, ball, cfg.hold_time)?;
    let grasped = held.is_some() && lift >= MIN_LIFT && max_slip < 0.005;
    let (world, _, recorder) = watched.finish();
    if let Some(r) = recorder {
        r.finish()?;
    }
    let stats = log.tracking;
    Ok(PickReport {
        seed,
        world: world.drawn().cloned(),
        ball_true: start[ball].into(),
        ball_detected: plan.target.into(),
        grasped,
        lift_m: lift,
        ee_error_mm: ee_error,
        peak_joint_speed_frac: stats.peak_speed_fraction,
        peak_tracking_error_rad: stats.peak_tracking_error,
        peak_joint_torque_frac: stats.peak_torque_fraction,
        sim_time_s: world.truth().sim.time(),
        wall_time_s: wall.elapsed().as_secs_f64(),
    })
}

/// Holds the arm still for `seconds`; returns how far (m) ball `ball`
/// moved relative to the grip point meanwhile (ground truth).
fn hold_still(watched: &mut Watched, ball: usize, seconds: f64) -> Result<f64> {
    let hold = watched.hold_command();
    let rel0 = rel_to_grip(watched, ball)?;
    let mut max_slip: f64 = 0.0;
    for _ in 0..(seconds / watched.period()).round() as usize {
        watched.send(&hold)?;
        max_slip = max_slip.max((rel_to_grip(watched, ball)? - rel0).norm());
    }
    Ok(max_slip)
}

fn rel_to_grip(watched: &mut Watched, ball: usize) -> Result<Vector3<f64>> {
    let scene = watched.world_mut().truth_mut();
    scene.sim.forward()?;
    let grip = scene.sim.site_pose(scene.ids.grip);
    Ok(grip.inverse_transform_vector(&(scene.true_ball_position(ball) - grip.translation.vector)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(seed: u64, grasped: bool, speed: f64, err: f64, ee: f64) -> PickReport {
        PickReport {
            world: None,
            seed,
            ball_true: [0.1, 0.2, 0.025],
            ball_detected: [0.1, 0.2, 0.025],
            grasped,
            lift_m: if grasped { 0.15 } else { 0.0 },
            ee_error_mm: ee,
            peak_joint_speed_frac: [speed, 0.1, 0.0, 0.0, 0.0, 0.0],
            peak_tracking_error_rad: err,
            peak_joint_torque_frac: [0.0; 6],
            sim_time_s: 4.0,
            wall_time_s: 1.0,
        }
    }

    #[test]
    fn pick_eval_summary_counts_grasps_worst_cases_and_failures() {
        let outcomes = vec![
            (3, Ok(report(3, true, 0.5, 0.01, 1.0))),
            (4, Ok(report(4, false, 0.7, 0.002, 0.5))),
            (5, Err(Error::NoBallDetected)),
            (6, Ok(report(6, true, 0.2, 0.003, 2.0))),
        ];
        let s = PickEvalSummary::of(BallKind::Pingpong, &outcomes);
        assert_eq!((s.seeds, s.grasped, s.success_rate), (4, 2, 0.5));
        assert_eq!(s.worst_peak_speed_frac, 0.7);
        assert_eq!(s.worst_tracking_error_rad, 0.01);
        assert_eq!(s.worst_ee_error_mm, 2.0);
        assert_eq!(
            s.failures,
            [
                "seed 4: not grasped (lift 0.000 m)",
                "seed 5: no ball found in the overhead image"
            ]
        );
        assert_eq!(
            s.to_text(),
            "Pingpong ball: 2/4 picks grasped (50.0 %); worst peak joint speed 70 % of its limit, \
             worst tracking error 0.0100 rad, worst grip error 2.00 mm\n  \
             seed 4: not grasped (lift 0.000 m)\n  seed 5: no ball found in the overhead image\n"
        );
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.starts_with(r#"{"ball":"pingpong","failures":["#), "{json}");
        for key in [
            "grasped",
            "seeds",
            "success_rate",
            "worst_ee_error_mm",
            "worst_peak_speed_frac",
            "worst_tracking_error_rad",
        ] {
            assert!(json.contains(&format!("\"{key}\":")), "{key}: {json}");
        }
    }

    #[test]
    fn pick_text_report_is_one_line() {
        let text = report(3, true, 0.5, 0.01, 1.0).to_text();
        assert!(
            text.starts_with("seed 3: ball at (0.1000, 0.2000) detected at (0.1000, 0.2000); grasped true")
        );
        assert!(text.contains("peak speed 50 % of limit"), "{text}");
        assert_eq!(text.lines().count(), 1);
    }
}
