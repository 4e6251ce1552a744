//! The robot's brain: what it knows ([`knowledge`]), how it sees
//! ([`vision`], [`perception`], [`calibration`]), moves ([`kinematics`],
//! [`control`]) and plans ([`pick`], [`throw`]). It reaches the world only
//! through [`crate::io`].

pub mod ballistics;
pub mod calibration;
pub mod clearance;
pub mod control;
pub mod kinematics;
pub mod knowledge;
pub mod latency;
pub mod limits;
pub mod perception;
pub mod pick;
pub mod runner;
pub mod throw;
pub mod twin;
pub mod vision;

use crate::brain::calibration::{CalibrationConfig, calibrate};
use crate::brain::control::TrackingStats;

use crate::brain::knowledge::{Knowledge, PARK_POSE};
use crate::brain::perception::believed_rack;
use crate::brain::pick::{PickConfig, PickPlan};
use crate::brain::runner::Runner;
use crate::brain::throw::{Belief, ModelPlanner, Planner, SeedPlanner, ThrowConfig, ThrowPlan, ThrowPlanner};
use crate::brain::twin::Twin;
use crate::brain::vision::{CupConfig, CupSpec, PinholeCamera};
use crate::error::Result;
use crate::io::{Body, Command, Observation};
use crate::plant::{BallKind, check_cup};
use nalgebra::{Point3, Vector3};

/// What a brain is asked to do in an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// Pick a ball up and hold it.
    Pick,
    /// Pick a ball up and throw it into cup `cup` (0 = apex).
    Throw { cup: usize },
}

/// What a brain tells of its episode: its own beliefs and plans (never
/// ground truth; the harness scores with that).
#[derive(Debug, Clone, Default)]
pub struct BrainLog {
    /// The camera as the brain calibrated it, and the fit's RMS (px).
    pub camera: Option<PinholeCamera>,
    pub calibration_rms_px: Option<f64>,
    /// The pick it planned (the detected ball and the joint targets).
    pub pick: Option<PickPlan>,
    /// Where it believed the cups' rims were.
    pub cups: Option<Vec<Vector3<f64>>>,
    /// The throw it planned and its clock at the planned release.
    pub throw: Option<ThrowPlan>,
    pub release_time: Option<f64>,
    /// The flight model's path from the nominal release state.
    pub planned_path: Vec<Vector3<f64>>,
    /// The joint controller's tracking over the episode.
    pub tracking: TrackingStats,
    /// The command latency it measured (control ticks).
    pub latency_ticks: Option<usize>,
}

/// A robot program: given its body and a goal, it runs until it is done.
/// The brain drives the loop, as a real robot's program does (each
/// [`Body::send`] lasts one control period), so that planning may take the
/// compute it needs between ticks. A brain written as a reactive policy
/// plugs in through [`Reactive`].
pub trait Brain {
    fn run(&mut self, body: &mut dyn Body, goal: Goal) -> Result<BrainLog>;
}

/// A brain as a policy: `act` maps each observation to the next command,
/// until it returns `None`.
pub trait Policy {
    fn act(&mut self, observation: &Observation) -> Option<Command>;
}

/// Runs a [`Policy`] as a [`Brain`].
#[derive(Debug, Clone)]
pub struct Reactive<P>(pub P);

impl<P: Policy> Brain for Reactive<P> {
    fn run(&mut self, body: &mut dyn Body, _goal: Goal) -> Result<BrainLog> {
        while let Some(command) = self.0.act(&body.observe()) {
            body.send(&command)?;
        }
        Ok(BrainLog::default())
    }
}

/// How far (m) from where it was told a cup may be found and still be taken
/// for that cup: half the rack's spacing would confuse neighbours; a cup is
/// 8 cm across, so 15 cm admits a cup moved by more than its width.
pub const RACK_SEARCH_RADIUS: f64 = 0.15;

/// The beer-pong player: calibrates its camera, finds the cups and the
/// balls, picks the nearest ball and throws it with planner `T`.
pub struct Player<T: ThrowPlanner> {
    knowledge: Knowledge,
    planner: T,
    /// Its own model, for the latency test's reference.
    twin: Twin,
    pub pick: PickConfig,
    pub throw: ThrowConfig,
    pub calibration: CalibrationConfig,
    pub cups: CupConfig,
    /// Image size of the looks at the table.
    pub camera_size: (u32, u32),
}

/// The player for `planner`, loaded from the brain's own files.
pub fn player(ball: BallKind, planner: Planner) -> Result<Box<dyn Brain + Send>> {
    Ok(match planner {
        Planner::Model => Box::new(Player::new(ball, ModelPlanner::new(ball)?)?),
        Planner::Seed => Box::new(Player::new(ball, SeedPlanner { ball })?),
    })
}

impl<T: ThrowPlanner> Player<T> {
    pub fn new(ball: BallKind, planner: T) -> Result<Player<T>> {
        Ok(Player {
            knowledge: Knowledge::load(ball)?,
            planner,
            twin: Twin::load(ball)?,
            pick: PickConfig::default(),
            throw: ThrowConfig::default(),
            calibration: CalibrationConfig::default(),
            cups: CupConfig::default(),
            camera_size: (640, 480),
        })
    }

    pub fn knowledge(&self) -> &Knowledge {
        &self.knowledge
    }

    /// Measures the latency, calibrates the camera, parks, looks at the
    /// table and picks.
    fn calibrate_look_pick(&mut self, runner: &mut Runner, log: &mut BrainLog) -> Result<Belief> {
        runner.wait(0.1)?;
        let latency_ticks = latency::measure(runner, &mut self.twin)?;
        runner.latency_ticks = latency_ticks;
        log::debug!("measured command latency: {latency_ticks} ticks");
        log.latency_ticks = Some(latency_ticks);
        let k = &self.knowledge;
        let calibration = calibrate(runner, k, &self.calibration)?;
        let camera = calibration.camera_at(self.camera_size.0, self.camera_size.1);
        log.calibration_rms_px = Some(calibration.rms_px);
        log.camera = Some(camera.clone());
        runner.move_to(PARK_POSE, self.pick.speed_fraction)?;
        runner.wait(0.2)?;
        let frame = crate::brain::pick::look(runner, &camera)?;
        let seen =
            crate::brain::perception::locate_cups(&frame, &CupSpec::NOMINAL, k.table_top_z, &self.cups);
        let cups = believed_rack(&k.rack, &seen, RACK_SEARCH_RADIUS);
        log.cups = Some(cups.clone());
        let (plan, others) = crate::brain::pick::reach_and_close(runner, &frame, k, &self.pick)?;
        let q_grasp = runner.sense().q;
        crate::brain::pick::lift(runner, &plan, &self.pick)?;
        log.pick = Some(plan);
        // Where the ball sits in the hand, from the detection at the grasp.
        let ee = kinematics::forward(&q_grasp);
        Ok(Belief {
            ball_in_ee: ee.inverse_transform_point(&Point3::from(plan.target)).coords,
            cups,
            other_ball: others.first().copied(),
            latency_ticks,
        })
    }

    fn throw_at(
        &mut self,
        runner: &mut Runner,
        cup: usize,
        belief: &Belief,
        log: &mut BrainLog,
    ) -> Result<()> {
        runner.wait(0.2)?;
        let plan = self.planner.plan(runner, cup, belief, &self.throw)?;
        log.planned_path = planned_path(&self.knowledge, &plan, belief);
        log.release_time = Some(crate::brain::throw::execute_swing(
            runner,
            &plan.swing,
            self.throw.finger_lead,
        )?);
        log.throw = Some(plan);
        Ok(())
    }
}

/// The flight model's path from a plan's nominal release state to the floor.
fn planned_path(k: &Knowledge, plan: &ThrowPlan, belief: &Belief) -> Vec<Vector3<f64>> {
    let mut s = crate::brain::throw::nominal_release(&plan.swing, belief);
    let mut path = vec![s.pos];
    while s.pos.z > 0.0 && path.len() < 3000 {
        s = k.flight.step(&s, 1e-3);
        path.push(s.pos);
    }
    path
}

impl<T: ThrowPlanner> Brain for Player<T> {
    fn run(&mut self, body: &mut dyn Body, goal: Goal) -> Result<BrainLog> {
        if let Goal::Throw { cup } = goal {
            check_cup(cup, self.knowledge.rack.len())?;
        }
        let mut runner = Runner::new(body, self.knowledge.limits);
        let mut log = BrainLog::default();
        let belief = self.calibrate_look_pick(&mut runner, &mut log)?;
        if let Goal::Throw { cup } = goal {
            self.throw_at(&mut runner, cup, &belief, &mut log)?;
        }
        log.tracking = runner.stats;
        Ok(log)
    }
}
