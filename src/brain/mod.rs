//! The robot's brain: what it knows ([`knowledge`]), how it sees
//! ([`vision`], [`perception`], [`calibration`]), moves ([`kinematics`],
//! [`control`]) and plans ([`pick`], [`throw`]). It reaches the world only
//! through [`crate::io`].

pub mod analytic_ik;
pub mod ballistics;
pub mod calibration;
pub mod call;
pub mod capture;
pub mod clearance;
pub mod control;
pub mod game;
pub mod kinematics;
pub mod knowledge;
pub mod latency;
pub mod let_go;
pub mod limits;
pub mod names;
pub mod observe;
pub mod perception;
pub mod pick;
pub mod rack;
pub mod reach;
pub mod rollout;
pub mod runner;
pub mod throw;
pub mod timeline;
pub mod tour;
pub mod twin;
pub mod vision;

use crate::brain::ballistics::BallState;
use crate::brain::calibration::CalibrationConfig;
use crate::brain::control::TrackingStats;

use crate::brain::knowledge::{Knowledge, PARK_POSE};
use crate::brain::perception::{CameraFrame, Snapshot};
use crate::brain::pick::{PickConfig, PickPlan};
use crate::brain::rack::{RackMemory, RackView};
use crate::brain::runner::Runner;
use crate::brain::throw::{
    Belief, ModelPlanner, Planner, SeedPlanner, SwingKind, ThrowConfig, ThrowPlan, ThrowPlanner,
};
use crate::brain::timeline::Phase;
use crate::brain::twin::{PATH_STEP, Twin};
use crate::brain::vision::{CupConfig, DetectedCup, PinholeCamera};
use crate::error::Result;
use crate::io::{Body, Command, Observation};
use crate::layout::Layout;
use crate::plant::{BallKind, check_cup};
use nalgebra::{Point3, Vector3};

/// What a brain is asked to do in an episode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Goal {
    /// Pick a ball up and hold it.
    Pick,
    /// Pick a ball up and throw it into cup `cup` (0 = apex).
    Throw { cup: usize },
    /// Play a game: throw until no cup is left or `max_throws` are spent;
    /// the first throws at the cups `calls` name (text, read against the
    /// rack as seen at each throw: [`call`]), the rest at cups it chooses.
    Game { max_throws: usize, calls: Vec<String> },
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
    /// A game's throws, as the robot saw them, and what it learned.
    pub throws: Vec<game::ThrowRecord>,
    /// The re-racks it saw (each time it named the rack afresh).
    pub reracks_seen: Vec<game::RerackSeen>,
    pub residual: game::Residuals,
    /// How late its hand lets go, as the game's watched throws showed.
    pub let_go: let_go::LetGo,
    /// Whether it saw no cup left at its last look.
    pub cleared: bool,
    /// The stages of its work, on its own clock.
    pub timeline: Vec<timeline::Span>,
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

/// How far (in rim radii) a cup it has seen may seem to move from one look
/// to the next and still be taken for itself: the detector scatters by
/// millimetres, a re-rack moves a cup by centimetres.
pub const TRACK_RADIUS_RIMS: f64 = 0.5;

/// The arm holds still this long at the parking pose before the camera
/// looks (s): the arm is out of the view there, so only the last of its
/// stopping needs to pass.
pub const LOOK_SETTLE: f64 = 0.02;

/// After a throw it waits this long (s) before it looks again: the ball
/// settles, a hit cup is taken away, the ball boy brings the ball back.
pub const BALL_BOY_WAIT: f64 = 2.5;

/// Looks in a row that find no ball to pick (each followed by a second's
/// wait) before a game gives up with the pick's error.
const LOOKS_WITHOUT_BALL: usize = 5;

/// Before each look after a throw, an image is taken this long (s) before
/// the look's own, parked: a ball that moved in between (a thrown ball
/// still rolling back, or put back by the ball boy meanwhile) is not
/// reached for yet. Longer than the ball boy lets a ball lie still before
/// putting it back (0.3 s, the game's rules), so that a ball about to be
/// put back cannot look still in both images.
pub const STILL_GAP: f64 = 0.5;

/// How far (m) a ball may seem to move between the two images and count as
/// still: the detector's scatter is under a millimetre.
pub const STILL_TOLERANCE: f64 = 0.003;

/// While the balls move, it waits [`STILL_GAP`] and looks again, at most
/// this many times; then it reaches for the ball as seen.
pub const STILL_LOOKS: usize = 8;

/// The cup a game throws at next: its index and rim as seen, and the plan.
struct Chosen {
    target: usize,
    rim: Vector3<f64>,
    plan: ThrowPlan,
}

/// Notes the rack as seen before a throw: a re-rack (logged; no cup of the
/// new names has been missed yet), and whether the last throw's cup still
/// stands (`missed_at`: the throws in a row at each cup that left it).
fn note_view(view: &RackView, log: &mut BrainLog, missed_at: &mut Vec<usize>) {
    if view.renamed {
        log::info!("the rack changed: {} cups, named afresh", view.rims.len());
        log.reracks_seen.push(game::RerackSeen {
            after_throws: log.throws.len(),
            rims: view.rims.iter().map(|r| (*r).into()).collect(),
        });
        missed_at.clear();
    }
    missed_at.resize(view.rims.len(), 0);
    if let Some(last) = log.throws.last().map(|t| t.target)
        && !view.renamed
        && last < view.rims.len()
    {
        missed_at[last] = if view.present[last] {
            missed_at[last] + 1
        } else {
            0
        };
    }
}

/// The beer-pong player: calibrates its camera, finds the cups and the
/// balls, picks the nearest ball and throws it with planner `T`.
pub struct Player<T: ThrowPlanner> {
    knowledge: Knowledge,
    planner: T,
    pub pick: PickConfig,
    pub throw: ThrowConfig,
    pub calibration: CalibrationConfig,
    pub cups: CupConfig,
    /// Image size of the looks at the table.
    pub camera_size: (u32, u32),
    /// The calibration tours' moves between places checked so far.
    tour_moves: std::cell::RefCell<tour::KnownMoves>,
}

/// The player for `planner`, loaded from the brain's own files and told
/// the `layout`.
pub fn player(ball: BallKind, layout: Layout, planner: Planner) -> Result<Box<dyn Brain + Send>> {
    let model = || ModelPlanner::on(ball, layout.table);
    Ok(match planner {
        Planner::Model => Box::new(Player::told(ball, layout, model()?)?),
        Planner::Seed => Box::new(Player::told(ball, layout, SeedPlanner { ball })?),
    })
}

impl<T: ThrowPlanner> Player<T> {
    /// A player told the stock layout (the seed's table and rack).
    pub fn new(ball: BallKind, planner: T) -> Result<Player<T>> {
        Player::told(ball, Layout::default(), planner)
    }

    /// A player told `layout`.
    pub fn told(ball: BallKind, layout: Layout, planner: T) -> Result<Player<T>> {
        Ok(Player {
            knowledge: Knowledge::for_layout(ball, layout)?,
            planner,
            pick: PickConfig::default(),
            throw: ThrowConfig::default(),
            calibration: CalibrationConfig::default(),
            cups: CupConfig::default(),
            camera_size: (640, 480),
            tour_moves: Default::default(),
        })
    }

    pub fn knowledge(&self) -> &Knowledge {
        &self.knowledge
    }

    /// Looks at the table, measures the latency, calibrates the camera and
    /// picks. Where the arm starts out of the camera's view
    /// ([`knowledge::out_of_view`]) the look comes first and the reach
    /// starts where the calibration left the arm; else it parks and looks
    /// after the calibration.
    fn calibrate_look_pick(&mut self, runner: &mut Runner, log: &mut BrainLog) -> Result<Belief> {
        let first = self.look_first(runner)?;
        let camera = self.prepare(runner, log)?;
        let (frame, seen) = match first {
            Some(shot) => self.seen_in(shot.through(&camera)),
            None => {
                self.park(runner)?;
                self.glance(runner, &camera)?
            }
        };
        let cups = self.rack_from(&seen);
        log.cups = Some(cups.clone());
        let balls = crate::brain::pick::balls_seen(&frame, &self.knowledge, &self.pick);
        self.pick_from(runner, balls, cups, log)
    }

    /// The image of a look taken where the arm stands, if it stands out of
    /// the camera's view.
    fn look_first(&self, runner: &mut Runner) -> Result<Option<Snapshot>> {
        if !knowledge::out_of_view(&runner.sense().q) {
            return Ok(None);
        }
        Ok(Some(self.snapshot(runner)?))
    }

    /// Measures the command latency and calibrates the camera; returns the
    /// camera at the looks' image size.
    fn prepare(&mut self, runner: &mut Runner, log: &mut BrainLog) -> Result<PinholeCamera> {
        runner.enter(Phase::Setup);
        runner.wait(0.1)?;
        // Its own model as the test's reference, loaded for the test and
        // let go after it (1.7 MB that the rest of the episode does not need).
        let mut twin = Twin::for_table(self.knowledge.ball, self.knowledge.layout.table)?;
        let latency_ticks = latency::measure(runner, &mut twin)?;
        drop(twin);
        runner.latency_ticks = latency_ticks;
        log::debug!("measured command latency: {latency_ticks} ticks");
        log.latency_ticks = Some(latency_ticks);
        let calibration =
            calibration::calibrate(runner, &self.knowledge, &self.calibration, &self.tour_moves)?;
        let camera = calibration.camera_at(self.camera_size.0, self.camera_size.1);
        log.calibration_rms_px = Some(calibration.rms_px);
        log.camera = Some(camera.clone());
        Ok(camera)
    }

    /// The cups: the rack it was told as `seen`, or the rims it sees.
    fn rack_from(&self, seen: &[DetectedCup]) -> Vec<Vector3<f64>> {
        let told = &self.knowledge.rack;
        if told.is_empty() {
            crate::brain::perception::rack_as_seen(seen)
        } else {
            crate::brain::perception::rack_present(told, seen, RACK_SEARCH_RADIUS).0
        }
    }

    /// Looks at the rack a game has left, against the one it remembers
    /// ([`RackMemory::look`]: looking again before it believes the rack
    /// changed): in the `first` image if one was taken, else (and for any
    /// look after it) parked.
    fn look_at_rack(
        &mut self,
        runner: &mut Runner,
        camera: &PinholeCamera,
        rack: &mut RackMemory,
        first: Option<Snapshot>,
    ) -> Result<(CameraFrame, RackView)> {
        let mut first = first.map(|shot| self.seen_in(shot.through(camera)));
        rack.look(|| match first.take() {
            Some(seen) => Ok(seen),
            None => {
                self.park(runner)?;
                self.glance(runner, camera)
            }
        })
    }

    /// To the parking pose, out of the camera's view, unless it is there.
    fn park(&self, runner: &mut Runner) -> Result<()> {
        if runner.hold != PARK_POSE {
            runner.enter(Phase::Park);
            runner.move_to(PARK_POSE, self.pick.speed_fraction)?;
        }
        Ok(())
    }

    /// A look from where it stands, after [`LOOK_SETTLE`] still: the
    /// image and the rims in it.
    fn glance(&self, runner: &mut Runner, camera: &PinholeCamera) -> Result<(CameraFrame, Vec<DetectedCup>)> {
        Ok(self.seen_in(self.snapshot(runner)?.through(camera)))
    }

    /// An image from where it stands, after [`LOOK_SETTLE`] still.
    fn snapshot(&self, runner: &mut Runner) -> Result<Snapshot> {
        runner.enter(Phase::Look);
        runner.wait(LOOK_SETTLE)?;
        crate::brain::pick::snapshot(runner, self.camera_size)
    }

    /// The rims in `frame`.
    fn seen_in(&self, frame: CameraFrame) -> (CameraFrame, Vec<DetectedCup>) {
        let k = &self.knowledge;
        let seen = crate::brain::perception::locate_cups(&frame, &k.cup, k.table_top_z, &self.cups);
        (frame, seen)
    }

    /// Picks the nearest of the `balls` seen (closing the fingers on it;
    /// the lift is left to the throw, which blends it into its wind-up);
    /// the belief the throw starts from.
    fn pick_from(
        &mut self,
        runner: &mut Runner,
        balls: Vec<Vector3<f64>>,
        cups: Vec<Vector3<f64>>,
        log: &mut BrainLog,
    ) -> Result<Belief> {
        let latency_ticks = runner.latency_ticks;
        let k = &self.knowledge;
        let (plan, others) = crate::brain::pick::reach_and_close(runner, balls, k, &self.pick)?;
        let q_grasp = runner.sense().q;
        log.pick = Some(plan);
        // Where the ball sits in the hand, from the detection at the grasp.
        let ee = kinematics::forward(&q_grasp);
        Ok(Belief {
            ball_in_ee: ee.inverse_transform_point(&Point3::from(plan.target)).coords,
            cups,
            other_ball: others.first().copied(),
            latency_ticks,
            let_go_late: None,
            lift: Some(plan.lift),
        })
    }

    /// A game: after the latency test and the calibration, rounds of look,
    /// pick, choose, throw and watch, learning from each throw, until no
    /// cup is left or `max_throws` are spent. The rack is the one it was
    /// told, or as it first saw it, less the cups it no longer sees, until
    /// it sees a re-rack ([`rack`]); what it learned per metre of throw
    /// holds across one. A look that finds no ball (the ball boy has not
    /// put it back yet) waits and looks again.
    fn play_game(
        &mut self,
        runner: &mut Runner,
        max_throws: usize,
        calls: &[String],
        log: &mut BrainLog,
    ) -> Result<()> {
        let mut first = self.look_first(runner)?;
        let camera = self.prepare(runner, log)?;
        let k = &self.knowledge;
        let track = TRACK_RADIUS_RIMS * k.cup.rim_radius;
        let mut rack = RackMemory::told(k.rack.clone(), track, RACK_SEARCH_RADIUS);
        let (mut looks_without_ball, mut looks_moving) = (0, 0);
        // Throws in a row at each cup that left it standing.
        let mut missed_at: Vec<usize> = Vec::new();
        // The balls seen a moment before the next look.
        let mut before: Option<Vec<Vector3<f64>>> = None;
        while log.throws.len() < max_throws {
            let (frame, view) = self.look_at_rack(runner, &camera, &mut rack, first.take())?;
            let balls = crate::brain::pick::balls_seen(&frame, &self.knowledge, &self.pick);
            let moving = before
                .take()
                .is_some_and(|b| !crate::brain::pick::balls_still(&b, &balls, STILL_TOLERANCE));
            if moving && looks_moving < STILL_LOOKS {
                looks_moving += 1;
                log::info!("a ball moved between two looks: looking again in {STILL_GAP} s");
                runner.enter(Phase::Wait);
                runner.wait(STILL_GAP)?;
                before = Some(balls);
                continue;
            }
            looks_moving = 0;
            note_view(&view, log, &mut missed_at);
            let called = calls.get(log.throws.len());
            let ranked = self.targets(called.map(String::as_str), &view, &missed_at)?;
            if ranked.is_empty() {
                log.cleared = true;
                break;
            }
            let picked = self.pick_or_wait(runner, balls, view.rims.clone(), log, &mut looks_without_ball)?;
            let Some(mut belief) = picked else { continue };
            belief.let_go_late = log.let_go.lateness();
            let residual = &log.residual;
            let reach = self.first_in_reach(
                runner,
                &ranked,
                &view.rims,
                &mut belief,
                residual,
                called.is_some(),
            )?;
            let Some(chosen) = reach else {
                log::info!("no cup left within reach");
                break;
            };
            self.throw_and_watch(runner, &camera, chosen, &belief, log)?;
            let early = self.await_ball_boy(runner)?;
            before = Some(crate::brain::pick::balls_seen(
                &early.through(&camera),
                &self.knowledge,
                &self.pick,
            ));
        }
        Ok(())
    }

    /// The cups to aim at, best first: the one `called` names, else the
    /// strategy's ranking ([`game::rank_targets`]) with the cups missed
    /// again and again put back ([`game::defer_stuck`]). Empty: none left.
    fn targets(&self, called: Option<&str>, view: &RackView, missed_at: &[usize]) -> Result<Vec<usize>> {
        let (cups, left) = (&view.rims, &view.present);
        Ok(match called {
            Some(text) => vec![self.called_cup(text, cups, left)?],
            None => {
                let ranked = game::rank_targets(cups, left, self.knowledge.cup.rim_radius);
                game::defer_stuck(&ranked, missed_at)
            }
        })
    }

    /// Picks one of the `balls` seen; `None` once it has waited a second
    /// because none is seen or within reach (the ball boy may not have put
    /// it back yet), for at most [`LOOKS_WITHOUT_BALL`] looks in a row.
    fn pick_or_wait(
        &mut self,
        runner: &mut Runner,
        balls: Vec<Vector3<f64>>,
        cups: Vec<Vector3<f64>>,
        log: &mut BrainLog,
        looks_without_ball: &mut usize,
    ) -> Result<Option<Belief>> {
        match self.pick_from(runner, balls, cups, log) {
            Err(crate::Error::NoBallDetected | crate::Error::NoBallInReach { .. })
                if *looks_without_ball < LOOKS_WITHOUT_BALL =>
            {
                *looks_without_ball += 1;
                runner.enter(Phase::Wait);
                runner.wait(1.0)?;
                Ok(None)
            }
            other => {
                let belief = other?;
                *looks_without_ball = 0;
                Ok(Some(belief))
            }
        }
    }

    /// The first of `ranked` it can reach, with its plan: what it learned
    /// may put a back cup beyond the limits. A `called` cup out of reach is
    /// an error, not a reason to throw at another.
    fn first_in_reach(
        &mut self,
        runner: &mut Runner,
        ranked: &[usize],
        cups: &[Vector3<f64>],
        belief: &mut Belief,
        residuals: &game::Residuals,
        called: bool,
    ) -> Result<Option<Chosen>> {
        for &target in ranked {
            match self.plan_aimed(runner, target, &cups[target], belief, residuals) {
                Ok(plan) => {
                    let rim = cups[target];
                    return Ok(Some(Chosen { target, rim, plan }));
                }
                Err(crate::Error::OutOfReach { .. }) if !called => continue,
                Err(e) => return Err(e),
            }
        }
        Ok(None)
    }

    /// Throws the chosen plan, watches where the ball went, learns from it
    /// and records the throw. Where it aimed is past the rim (its
    /// residual's correction and the cup's clean window, `capture`), and
    /// that is what it learns against.
    fn throw_and_watch(
        &mut self,
        runner: &mut Runner,
        camera: &PinholeCamera,
        chosen: Chosen,
        belief: &Belief,
        log: &mut BrainLog,
    ) -> Result<()> {
        let Chosen { target, rim, plan } = chosen;
        let (aimed, swing) = (plan.aim_point, plan.kind);
        self.execute(runner, plan, belief, log)?;
        let t = log.release_time.unwrap_or(f64::NAN);
        let planned = log.throw.as_ref().map(|p| planned_start(p, belief));
        let watched = match planned {
            Some((planned, let_go)) => {
                let flight = &self.knowledge.flight;
                let path = &log.planned_path;
                observe::watch_landing(runner, camera, flight, &planned, path, t + let_go, aimed.z)?
                    .map(|w| (w, let_go))
            }
            None => None,
        };
        let watched = watched.map(|w| self.learn_from(camera, w, &aimed, swing, belief, log));
        log.throws.push(game::ThrowRecord {
            target,
            rim: rim.into(),
            aimed: aimed.into(),
            observed: watched.map(|w| w.0),
            seen: watched.map(|w| w.1),
            release_time: t,
            swing,
        });
        Ok(())
    }

    /// While the ball settles, the cup (if hit) is taken away and the ball
    /// boy brings the ball back: the arm parks, then waits out the rest of
    /// [`BALL_BOY_WAIT`]. Returns the image taken [`STILL_GAP`] before the
    /// wait ends, parked, to tell the next look's balls still or moving.
    fn await_ball_boy(&self, runner: &mut Runner) -> Result<Snapshot> {
        let waited_from = runner.sense().time;
        self.park(runner)?;
        runner.enter(Phase::Wait);
        let parked_in = runner.sense().time - waited_from;
        // In whole ticks, so that the two waits add up to the one before.
        let dt = runner.period();
        let ticks = |s: f64| (s / dt).round().max(0.0);
        let (rest, gap) = (ticks(BALL_BOY_WAIT - parked_in), ticks(STILL_GAP));
        runner.wait((rest - gap).max(0.0) * dt)?;
        let early = crate::brain::pick::snapshot(runner, self.camera_size)?;
        runner.wait(rest.min(gap) * dt)?;
        Ok(early)
    }

    /// Plans a throw at `target` (its rim seen at `rim`), aimed where what
    /// it learned of the swing that reaches it says (the arm's swing first;
    /// if that cannot reach, the long one's, planned again with its own),
    /// letting go the margin after the release instant, or on it where the
    /// margin's lost speed is out of reach.
    fn plan_aimed(
        &mut self,
        runner: &mut Runner,
        target: usize,
        rim: &Vector3<f64>,
        belief: &mut Belief,
        residuals: &game::Residuals,
    ) -> Result<ThrowPlan> {
        let (mut plan, cfg) = margin_if_in_reach(&self.throw.clone(), |cfg| {
            self.plan_aimed_with(runner, target, rim, belief, residuals, cfg)
        })?;
        // Every throw of a game is watched.
        self.planner.probe_let_go(runner, belief, &mut plan, &cfg)?;
        Ok(plan)
    }

    /// [`Self::plan_aimed`] under `cfg`, before the let-go probes.
    fn plan_aimed_with(
        &mut self,
        runner: &mut Runner,
        target: usize,
        rim: &Vector3<f64>,
        belief: &mut Belief,
        residuals: &game::Residuals,
        cfg: &ThrowConfig,
    ) -> Result<ThrowPlan> {
        let arm_aim = residuals.of(SwingKind::Arm).aim_for(rim);
        belief.cups[target] = arm_aim;
        // Where the flight model says only the long swing reaches, that
        // swing is aimed with its own residual from the start (the arm
        // winds up once, for it).
        let wind_up = self.planner.wind_up(runner, target, belief, cfg);
        if let Some((_, kind)) = wind_up {
            let aim = residuals.of(kind).aim_for(rim);
            if aim != arm_aim {
                belief.cups[target] = aim;
                return self.plan_long_only(runner, target, belief, cfg);
            }
        }
        wind_up_at(runner, wind_up, belief)?;
        let plan = self.planner.plan(runner, target, belief, cfg)?;
        let aim = residuals.of(plan.kind).aim_for(rim);
        if aim == belief.cups[target] {
            return Ok(plan);
        }
        // Planned again with the long swing alone: the arm's swing may
        // reach where the long one's residual aims, short of its own aim,
        // and thrown there it misses by its own error, every throw.
        belief.cups[target] = aim;
        self.plan_long_only(runner, target, belief, cfg)
    }

    /// A plan with the long swing alone, wound up for it first.
    fn plan_long_only(
        &mut self,
        runner: &mut Runner,
        target: usize,
        belief: &mut Belief,
        cfg: &ThrowConfig,
    ) -> Result<ThrowPlan> {
        let long_only = ThrowConfig {
            arm_swing: false,
            ..cfg.clone()
        };
        self.wind_up_for(runner, target, belief, &long_only)?;
        self.planner.plan(runner, target, belief, &long_only)
    }

    /// Learns from a watched throw of a `kind` swing (its flight seen, and
    /// when the fit's clock starts: s after the release instant): how
    /// late the hand let go, and what is left of the miss once that is
    /// accounted for, per metre of throw. Returns the landing and how the
    /// flight was seen.
    fn learn_from(
        &self,
        camera: &PinholeCamera,
        (w, let_go): (observe::SeenLanding, f64),
        aimed: &Vector3<f64>,
        kind: SwingKind,
        belief: &Belief,
        log: &mut BrainLog,
    ) -> ([f64; 2], observe::SeenFlight) {
        let earliest = -belief.expected_let_go_late();
        let (w, late) = self.read_let_go(camera, w, (let_go, earliest), aimed.z, log);
        let (seen, mut how) = (w.landing, w.how);
        match late {
            Some(l) => {
                let absolute = belief.expected_let_go_late() + l.late;
                log::info!("the hand let go {:.1} ms late", absolute * 1e3);
                log.let_go.learn(absolute);
                how.let_go_late_s = Some(absolute);
                log.residual
                    .learn(kind, aimed, [seen[0] - l.shift[0], seen[1] - l.shift[1]]);
            }
            None => log.residual.learn(kind, aimed, seen),
        }
        (seen, how)
    }

    /// How late the hand let go, from the watched flight `w` against the
    /// plan's probes, and the flight as fitted once that is believed. The
    /// fit's prior is the plan, whose hand lets go on time, and one camera
    /// sees little of a flight's depth, so a late hand's flight is first
    /// fitted part of the way towards the plan's and read early (a hand
    /// 6 ms late read 4.3 ms, the landing seen 6.3 mm long); fitted again
    /// about the flight that the first reading says, it is read again
    /// (4.6 ms, 5.3 mm; a second refit changes that by 0.01 ms). Never
    /// `earliest` (s against the plan) or sooner: the hand's nominal
    /// latency, before which it cannot let go.
    fn read_let_go(
        &self,
        camera: &PinholeCamera,
        w: observe::SeenLanding,
        (let_go, earliest): (f64, f64),
        rim_z: f64,
        log: &BrainLog,
    ) -> (observe::SeenLanding, Option<let_go::LateLetGo>) {
        let flight = &self.knowledge.flight;
        let Some(plan) = log.throw.as_ref() else {
            return (w, None);
        };
        let read = |w: &observe::SeenLanding| {
            let_go::late_let_go(flight, &w.fit, let_go, &plan.probes, rim_z, earliest)
        };
        let Some(first) = read(&w) else {
            return (w, None);
        };
        let again = let_go::state_at(flight, &plan.probes, first.late, let_go)
            .and_then(|prior| w.watch.clone().fit(camera, flight, &prior))
            .and_then(|w2| read(&w2).map(|l| (w2, l)));
        match again {
            Some((w2, l)) => (w2, Some(l)),
            None => (w, Some(first)),
        }
    }

    /// The cup `text` calls in the rack as seen (`cups`, those `left`
    /// standing): named as [`names`] names it now. A called cup not
    /// standing is an error, not a throw at another.
    fn called_cup(&self, text: &str, cups: &[Vector3<f64>], left: &[bool]) -> Result<usize> {
        let rims: Vec<[f64; 2]> = cups.iter().map(|c| [c.x, c.y]).collect();
        let names = names::cup_names(&rims, self.knowledge.cup.rim_radius).unwrap_or_default();
        let cup = call::parse_call(text, &names, cups.len())?;
        if !left[cup] {
            return Err(crate::Error::CupGone {
                cup,
                name: names.get(cup).cloned(),
            });
        }
        log::info!("called: \"{text}\": cup {cup}");
        Ok(cup)
    }

    fn throw_at(
        &mut self,
        runner: &mut Runner,
        cup: usize,
        belief: &Belief,
        log: &mut BrainLog,
    ) -> Result<()> {
        let mut belief = belief.clone();
        let (plan, _) = margin_if_in_reach(&self.throw.clone(), |cfg| {
            self.wind_up_for(runner, cup, &mut belief, cfg)?;
            self.planner.plan(runner, cup, &belief, cfg)
        })?;
        self.execute(runner, plan, &belief, log)
    }

    /// Winds the arm up where the planner's swings at `cup` will start
    /// (lifting the ball on the way, if the pick left that to the throw),
    /// so that it plans from the wound-up arm as sensed; nothing for a
    /// planner that plans first.
    fn wind_up_for(
        &self,
        runner: &mut Runner,
        cup: usize,
        belief: &mut Belief,
        cfg: &ThrowConfig,
    ) -> Result<()> {
        let wind_up = self.planner.wind_up(runner, cup, belief, cfg);
        wind_up_at(runner, wind_up, belief)
    }

    /// Swings and releases as `plan` says; logs the plan, its flight and
    /// the release time.
    fn execute(
        &mut self,
        runner: &mut Runner,
        plan: ThrowPlan,
        belief: &Belief,
        log: &mut BrainLog,
    ) -> Result<()> {
        // Not needed while the arm throws and the camera watches: the
        // process's peak is then lower by the kept wind-up's world.
        self.planner.forget();
        log.planned_path = planned_path(&self.knowledge, &plan, belief);
        log.release_time = Some(crate::brain::throw::execute_swing(
            runner,
            &plan.swing,
            belief.lift,
            plan.finger_lead,
        )?);
        log.throw = Some(plan);
        Ok(())
    }
}

/// A plan under `cfg`, its hand letting go the margin after the release
/// instant, or, where the margin's lost speed puts the cup out of reach,
/// under none (letting go on the instant): with the config it was made
/// under.
fn margin_if_in_reach<T>(
    cfg: &ThrowConfig,
    mut plan: impl FnMut(&ThrowConfig) -> Result<T>,
) -> Result<(T, ThrowConfig)> {
    match plan(cfg) {
        Err(crate::Error::OutOfReach { .. }) if cfg.let_go_margin > 0.0 => {
            let none = ThrowConfig {
                let_go_margin: 0.0,
                ..cfg.clone()
            };
            Ok((plan(&none)?, none))
        }
        other => Ok((other?, cfg.clone())),
    }
}

/// Winds the arm up as the planner said ([`ThrowPlanner::wind_up`]), if
/// it gave a pose, lifting the ball on the way where the pick left that.
fn wind_up_at(
    runner: &mut Runner,
    wind_up: Option<(Option<crate::brain::kinematics::Joints>, SwingKind)>,
    belief: &mut Belief,
) -> Result<()> {
    match wind_up {
        Some((Some(pose), _)) => crate::brain::throw::wind_up(runner, pose, belief.lift.take()),
        _ => Ok(()),
    }
}

/// The ball's state as planned when the hand lets it go, and when that is
/// after the release instant the swing was timed for (s): where the chosen
/// rollout had it, else the swing's nominal release state, at once.
fn planned_start(plan: &ThrowPlan, belief: &Belief) -> (BallState, f64) {
    let nominal = crate::brain::throw::nominal_release(&plan.swing, belief);
    plan.imagined
        .as_ref()
        .and_then(|f| Some((f.start_state()?, f.let_go_after)))
        .unwrap_or((nominal, 0.0))
}

/// The planned flight from the let-go to the floor, a point a tick: the
/// chosen rollout's to the rims' height, the flight model's on from there.
fn planned_path(k: &Knowledge, plan: &ThrowPlan, belief: &Belief) -> Vec<Vector3<f64>> {
    let mut path = plan.imagined.as_ref().map(|f| f.path.clone()).unwrap_or_default();
    let mut s = match path.as_slice() {
        [.., a, b] => BallState {
            pos: *b,
            vel: (b - a) / PATH_STEP,
            // The spin decays little over a flight (the model's angular drag).
            omega: plan.imagined.as_ref().map_or(Vector3::zeros(), |f| f.spin),
        },
        _ => {
            let (s, _) = planned_start(plan, belief);
            path = vec![s.pos];
            s
        }
    };
    while s.pos.z > 0.0 && path.len() < 3000 {
        s = k.flight.step(&s, PATH_STEP);
        path.push(s.pos);
    }
    path
}

impl<T: ThrowPlanner> Brain for Player<T> {
    fn run(&mut self, body: &mut dyn Body, goal: Goal) -> Result<BrainLog> {
        if let Goal::Throw { cup } = goal {
            check_cup(cup, self.knowledge.layout.cup_count())?;
        }
        self.planner.start_over();
        let mut runner = Runner::new(body, self.knowledge.limits);
        let mut log = BrainLog::default();
        match goal {
            Goal::Game { max_throws, calls } => self.play_game(&mut runner, max_throws, &calls, &mut log)?,
            Goal::Throw { cup } => {
                let belief = self.calibrate_look_pick(&mut runner, &mut log)?;
                self.throw_at(&mut runner, cup, &belief, &mut log)?;
            }
            Goal::Pick => {
                self.calibrate_look_pick(&mut runner, &mut log)?;
                if let Some(plan) = &log.pick {
                    crate::brain::pick::lift(&mut runner, plan, &self.pick)?;
                }
            }
        }
        runner.timeline.close(runner.sense().time);
        log.timeline = runner.timeline.spans().to_vec();
        log.tracking = runner.stats;
        Ok(log)
    }
}
