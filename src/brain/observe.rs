//! Watching a throw: the overhead camera's sightings of the ball in free
//! flight, and the flight fitted to them.
//!
//! One camera cannot tell how far away a ball is from one frame: its rays
//! from 2 m up are nearly parallel, and a ball 4 cm nearer the camera
//! images where one 2 cm farther along would. Over a flight it can:
//! gravity is known, so the heights the ball must have had at the frames'
//! times pin the depth. The fit is the flight model's (the robot's nominal
//! gravity and drag law) from a release state it does not know exactly
//! (the gripper lets go late or early, the hand pushes) and with a drag
//! scale it does not know (the ball's real drag and the air's density),
//! and where that does not explain the sightings, with a spin it does not
//! know (the fingers roll the ball off: a ping-pong ball's spin curves it),
//! least squares on the sightings' pixel errors, with the plan as a weak
//! prior. Sightings are taken in time order from high above the rims and
//! kept while the flight fitted so far explains them: the first one that
//! leaves it is where the ball hit something (a rim), and it and the rest
//! are not free flight.

use crate::brain::ballistics::{BallState, FlightModel};
use crate::brain::runner::Runner;
use crate::brain::vision::{DetectorConfig, PinholeCamera, ball_coloured_blobs};
use crate::error::Result;
use crate::io::Window;
use nalgebra::{DMatrix, DVector, Vector3};

/// The ball's silhouette centroid in one frame, `t` seconds after the
/// planned release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    pub t: f64,
    pub centroid: [f64; 2],
}

/// Time between the frames it watches with (s): a 167 Hz camera (10 ms
/// was tried: 40 % less rendering, but landings seen up to 6 mm off).
pub const FRAME_STEP: f64 = 0.006;
/// It watches until this long after the planned pass through the rims'
/// height (s).
const WATCH_AFTER: f64 = 0.012;
/// How far from where the plan puts it a blob may be and still be the
/// ball (px): a throw 10 cm off its plan at 1.3 m from the camera.
const GATE_PX: f64 = 60.0;
/// The smallest blob that may be the ball, as a share of the silhouette the
/// plan's ball would make: the ball seen in part behind a rim is still
/// taken, a stray pixel or two of the scene in the balls' colour range is
/// not. On seed 1's six-cup rack one still pixel of the rack, nearer the
/// plan (2–3 cm off) than the ball's 260–276 pixels, was taken for the
/// ball in three frames, and the fit followed.
const MIN_AREA_SHARE: f64 = 0.3;

/// Frames of the flight from when the planned ball is in view until just
/// after it would pass the rims' height (`path`: the planned flight from
/// the release at `release_time`, 1 ms a point), each with the blob
/// nearest where the plan puts the ball.
pub fn watch_flight(
    runner: &mut Runner,
    camera: &PinholeCamera,
    path: &[Vector3<f64>],
    release_time: f64,
    rim_z: f64,
    radius: f64,
) -> Result<Vec<Sighting>> {
    let Some(cross) = path.windows(2).position(|w| w[0].z >= rim_z && w[1].z < rim_z) else {
        return Ok(Vec::new());
    };
    let Some(first) = path.iter().position(|p| in_view(camera, p, radius)) else {
        return Ok(Vec::new());
    };
    let (start, end) = (first as f64 * 1e-3, cross as f64 * 1e-3 + WATCH_AFTER);
    let now = runner.sense().time - release_time;
    if start > now {
        runner.wait(start - now)?;
    }
    let mut sightings = Vec::new();
    loop {
        let t = runner.sense().time - release_time;
        if t > end {
            break;
        }
        let i = (t / 1e-3).round().max(0.0) as usize;
        if let Some(planned) = path.get(i)
            && let Some(centroid) = sight(runner, camera, planned, radius)?
        {
            sightings.push(Sighting { t, centroid });
        }
        runner.wait(FRAME_STEP)?;
    }
    Ok(sightings)
}

/// Whether a ball at `p` images wholly inside the frame.
fn in_view(camera: &PinholeCamera, p: &Vector3<f64>, radius: f64) -> bool {
    let Some([u, v]) = camera.sphere_centroid(p, radius) else {
        return false;
    };
    let margin = camera.focal * radius / (camera.position - p).norm() + 2.0;
    (margin..camera.width as f64 - margin).contains(&u)
        && (margin..camera.height as f64 - margin).contains(&v)
}

/// The ball's silhouette centroid in one frame: the yellow blob nearest
/// where the camera would see the planned position, within [`GATE_PX`]
/// and not under [`MIN_AREA_SHARE`] of the planned ball's size.
/// Only the window the gate can reach is read out of the camera.
fn sight(
    runner: &mut Runner,
    camera: &PinholeCamera,
    planned: &Vector3<f64>,
    radius: f64,
) -> Result<Option<[f64; 2]>> {
    let Some(expected) = camera.sphere_centroid(planned, radius) else {
        return Ok(None);
    };
    let (w, h) = (camera.width, camera.height);
    // The gate, the silhouette's radius and a margin so that a blob in the
    // gate is wholly in the window.
    let half = GATE_PX + camera.focal * radius / (camera.position - planned).norm() + 4.0;
    let cfg = DetectorConfig::default();
    let Some(window) = Window::around(expected, half, (w, h), cfg.search_stride) else {
        return Ok(None);
    };
    let image = runner.capture_window(w, h, window)?;
    let distance = |c: [f64; 2]| (c[0] - expected[0]).hypot(c[1] - expected[1]);
    let min_area = MIN_AREA_SHARE * camera.sphere_area(planned, radius);
    // A flying ball is no table-top ball: every yellow blob is looked at.
    let nearest = ball_coloured_blobs(&image, &cfg)
        .iter()
        .filter(|b| f64::from(b.area) >= min_area)
        .map(|b| b.shifted(window.x, window.y).centroid)
        .filter(|c| distance(*c) < GATE_PX)
        .min_by(|a, b| distance(*a).total_cmp(&distance(*b)));
    log::trace!(
        "sighting at {:.4} s: expected at {expected:.3?}, seen at {nearest:.3?}",
        runner.sense().time
    );
    Ok(nearest)
}

/// How well it believes it knows what it fits, before it has seen the
/// flight: priors of the least squares, one standard deviation each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitPriors {
    /// A centroid's error (px): the blob's edge pixels under image noise.
    pub pixel: f64,
    /// The release position along the planned path (m) and the velocity
    /// (m/s) against the plan's: the gripper's release jitter (tens of ms
    /// at 4 m/s) and the swing's tracking error.
    pub position: f64,
    pub velocity: f64,
    /// The release position across the planned path (m): a late or early
    /// hand moves the ball along its path, while across it the hand's
    /// place is known from the joints and only the fingers' push moves it.
    /// Without it, a flight high under the regulation table's camera
    /// (2.8 m) was seen up to 6 cm along the throw towards the plan.
    pub position_across: f64,
    /// The spin (rad/s) against the plan's, where it is fitted: the
    /// fingers that roll a ball off spin it up to about 10 rad/s unlike
    /// the plan (the fits of a ping-pong game's long swings).
    pub spin: f64,
    /// The drag against the nominal, as a factor (the world's drag
    /// coefficient and air density ranges).
    pub drag: f64,
}

impl Default for FitPriors {
    fn default() -> Self {
        FitPriors {
            pixel: 0.5,
            position: 0.1,
            position_across: 0.02,
            velocity: 0.5,
            spin: 30.0,
            drag: 1.0,
        }
    }
}

/// A sighting that does not follow the flight fitted so far by more than
/// this (px) is not free flight. The rendered ball's centroid errs by
/// about 0.06 px RMS (measured on the fits of a ten-cup game).
const LEAVES_PX: f64 = 1.0;
/// A sighting near the rims joins the free flight within this many times
/// the sure sightings' RMS error, and never needs to be nearer than
/// [`JOINS_MIN_PX`]: a ball grazing a rim leaves its flight by less than
/// a pixel at first, and once joined drags the fit.
const JOINS_RMS: f64 = 5.0;
const JOINS_MIN_PX: f64 = 0.3;
/// A fit whose sure sightings err by more than this RMS (px) is no fit:
/// it has found a flight that images almost as the ball did, nearer the
/// camera (measured: 0.38 px there against 0.06 px for the truth's).
const NOT_A_FIT_PX: f64 = 0.25;
/// Sightings with the ball this long before the planned pass through the
/// rims' height (s) are free flight whatever they show: the ball is then
/// more than 10 cm above the rims.
const SURELY_FREE: f64 = 0.04;
/// Sightings needed for a fit.
const MIN_SIGHTINGS: usize = 6;

/// How a throw's flight was seen (for the logs and reports).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeenFlight {
    /// Frames that found the ball, and of them those kept as free flight.
    pub frames: usize,
    pub kept: usize,
    /// RMS of the kept sightings' errors against the fitted flight (px).
    pub rms_px: f64,
    /// The fitted drag as a factor of the nominal.
    pub drag: f64,
    /// How late the hand let go, from this flight (s against the nominal
    /// latency; [`crate::brain::let_go`]), where it could tell.
    #[serde(default)]
    pub let_go_late_s: Option<f64>,
}

/// Watches a throw released at `release_time` (the robot's clock) whose
/// planned release state is `planned` and planned flight `path` (1 ms a
/// point), and fits its flight: where it came down through `rim_z`, how
/// it was seen and the fit. `None` where too few frames found the ball.
pub fn watch_landing(
    runner: &mut Runner,
    camera: &PinholeCamera,
    flight: &FlightModel,
    planned: &BallState,
    path: &[Vector3<f64>],
    release_time: f64,
    rim_z: f64,
) -> Result<Option<SeenLanding>> {
    let sightings = watch_flight(runner, camera, path, release_time, rim_z, flight.radius)?;
    let Some(cross) = path.windows(2).position(|w| w[0].z >= rim_z && w[1].z < rim_z) else {
        return Ok(None);
    };
    let watch = Watch {
        sightings,
        cross_t: cross as f64 * 1e-3,
        rim_z,
    };
    Ok(watch.fit(camera, flight, planned))
}

/// What a watch saw of a flight: the sightings (s after the planned
/// release) and when the plan passed the rims' height `rim_z`.
#[derive(Debug, Clone, PartialEq)]
pub struct Watch {
    pub sightings: Vec<Sighting>,
    pub cross_t: f64,
    pub rim_z: f64,
}

impl Watch {
    /// The flight fitted to the sightings with `prior` as the release
    /// state believed before they were seen, and where it came down.
    pub fn fit(self, camera: &PinholeCamera, flight: &FlightModel, prior: &BallState) -> Option<SeenLanding> {
        let fit = fit_flight(
            camera,
            flight,
            prior,
            &self.sightings,
            self.cross_t,
            &FitPriors::default(),
        )?;
        let how = SeenFlight {
            frames: self.sightings.len(),
            kept: fit.kept,
            rms_px: fit.rms_px,
            drag: fit.drag,
            let_go_late_s: None,
        };
        Some(SeenLanding {
            landing: fit.crossing(flight, self.rim_z)?,
            how,
            fit,
            watch: self,
        })
    }
}

/// Where a watched flight came down through the rims' height, how it was
/// seen, the fit and the watch it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct SeenLanding {
    pub landing: [f64; 2],
    pub how: SeenFlight,
    pub fit: FlightFit,
    pub watch: Watch,
}

/// A flight fitted to sightings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightFit {
    /// The ball's state at the planned release (for a late release, where
    /// the ball would have been had it been flying then).
    pub start: BallState,
    /// The drag as a factor of the nominal.
    pub drag: f64,
    /// RMS of the kept sightings' errors (px).
    pub rms_px: f64,
    /// Sightings kept as free flight, and left out after the first that
    /// left the fit.
    pub kept: usize,
    pub left_out: usize,
}

impl FlightFit {
    /// The flight model with the fitted drag.
    pub fn flight(&self, flight: &FlightModel) -> FlightModel {
        with_drag(flight, self.drag)
    }

    /// Where the fitted flight comes down through height `z`.
    pub fn crossing(&self, flight: &FlightModel, z: f64) -> Option<[f64; 2]> {
        let (c, _) = self.flight(flight).cross_descending(&self.start, z, 1e-3, 3.0)?;
        Some([c.pos.x, c.pos.y])
    }
}

/// Fits the flight to `sightings` (in time order), starting from the
/// planned release state `planned`, and keeps sightings up to the first
/// that leaves it after `SURELY_FREE` before `cross_t` (the planned pass
/// through the rims' height, s after release). `None` with fewer than
/// `MIN_SIGHTINGS` free ones.
pub fn fit_flight(
    camera: &PinholeCamera,
    flight: &FlightModel,
    planned: &BallState,
    sightings: &[Sighting],
    cross_t: f64,
    priors: &FitPriors,
) -> Option<FlightFit> {
    // The spin is freed only where the flight without it is no fit: the
    // one camera sees a spin about the ball's sideways axis (a lift) much
    // as it sees drag and depth, so a spin freed on every throw costs the
    // rest their accuracy (ping-pong landings seen a median 2.3 mm off,
    // against 1.4 mm).
    let setting = Setting {
        camera,
        flight,
        planned,
        priors,
    };
    [Unknowns::Flight, Unknowns::FlightAndSpin]
        .into_iter()
        .find_map(|unknowns| fit_flight_as(&setting, sightings, cross_t, unknowns))
}

/// [`fit_flight`] with these unknowns.
fn fit_flight_as(
    setting: &Setting,
    sightings: &[Sighting],
    cross_t: f64,
    unknowns: Unknowns,
) -> Option<FlightFit> {
    let planned = setting.planned;
    let sure = sightings
        .iter()
        .take_while(|s| s.t <= cross_t - SURELY_FREE)
        .count();
    if sure < MIN_SIGHTINGS {
        return None;
    }
    // High above the rims nothing can deflect the ball, but a frame can
    // still be wrong (the hand or the other ball in the blob): the worst
    // is set aside while any leaves the fit.
    let mut free: Vec<Sighting> = sightings[..sure].to_vec();
    let (mut params, sure_rms) = loop {
        // Each fit starts from the plan: a wrong frame can have led the
        // last one astray (towards the camera, where a flight that images
        // the same is shorter).
        let params = least_squares(
            &setting.problem(&free),
            Params::from_state(planned, 1.0),
            unknowns,
        )?;
        let errors = setting.problem(&free).pixel_errors(&params);
        let (worst, err) = errors
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        if err <= LEAVES_PX || free.len() <= MIN_SIGHTINGS {
            break (params, rms(&errors));
        }
        free.remove(worst);
    };
    if sure_rms > NOT_A_FIT_PX {
        return None;
    }
    // Later sightings join while the flight fitted so far explains them
    // as well as it does the sure ones; the first that does not is where
    // the ball hit something.
    let leaves = (JOINS_RMS * sure_rms).clamp(JOINS_MIN_PX, LEAVES_PX);
    for next in &sightings[sure..] {
        let one = setting.problem(std::slice::from_ref(next));
        if one.pixel_errors(&params)[0] > leaves {
            break;
        }
        free.push(*next);
        params = least_squares(&setting.problem(&free), params, unknowns)?;
    }
    let kept = free.len();
    let errors = setting.problem(&free).pixel_errors(&params);
    log::debug!(
        "flight fit ({unknowns:?}): {} of {} sightings, errors (px) {errors:.2?}",
        kept,
        sightings.len()
    );
    let rms_px = rms(&errors);
    Some(FlightFit {
        start: params.state(),
        drag: params.drag,
        rms_px,
        kept,
        left_out: sightings.len() - kept,
    })
}

/// Root mean square of pixel errors.
fn rms(errors: &[f64]) -> f64 {
    (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt()
}

/// The fitted unknowns: the release position, velocity and spin, and the
/// drag factor. The spin is seen through the air's added-mass force
/// across the ball's path; the fingers that roll the ball off a long
/// swing spin it unlike the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params {
    pos: Vector3<f64>,
    vel: Vector3<f64>,
    omega: Vector3<f64>,
    drag: f64,
}

const N_PARAMS: usize = 10;

/// Which of the [`Params`] a fit frees; the rest stay as planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Unknowns {
    /// The release position and velocity and the drag.
    Flight,
    /// Those and the spin.
    FlightAndSpin,
}

/// Each parameter's forward-difference step for the Jacobian, in
/// [`Params::get`]'s order.
const STEPS: [f64; N_PARAMS] = [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-3, 1e-3, 1e-3, 1e-5];

impl Unknowns {
    /// Whether the fit frees parameter `k` ([`Params::get`]'s index).
    fn frees(self, k: usize) -> bool {
        match self {
            Unknowns::Flight => !(6..9).contains(&k),
            Unknowns::FlightAndSpin => true,
        }
    }

    /// The freed parameters' indices, with each one's Jacobian step.
    fn steps(self) -> Vec<(usize, f64)> {
        (0..N_PARAMS)
            .filter(|&k| self.frees(k))
            .map(|k| (k, STEPS[k]))
            .collect()
    }
}

impl Params {
    fn from_state(s: &BallState, drag: f64) -> Params {
        Params {
            pos: s.pos,
            vel: s.vel,
            omega: s.omega,
            drag,
        }
    }

    fn get(&self, k: usize) -> f64 {
        match k {
            0..3 => self.pos[k],
            3..6 => self.vel[k - 3],
            6..9 => self.omega[k - 6],
            _ => self.drag,
        }
    }

    fn with(mut self, k: usize, v: f64) -> Params {
        match k {
            0..3 => self.pos[k] = v,
            3..6 => self.vel[k - 3] = v,
            6..9 => self.omega[k - 6] = v,
            _ => self.drag = v,
        }
        self
    }

    fn state(&self) -> BallState {
        BallState {
            pos: self.pos,
            vel: self.vel,
            omega: self.omega,
        }
    }
}

/// The flight model with its drag (air and viscous) scaled by `k`.
fn with_drag(flight: &FlightModel, k: f64) -> FlightModel {
    FlightModel {
        blunt_drag: flight.blunt_drag * k,
        viscosity: flight.viscosity * k,
        ..*flight
    }
}

/// What a fit holds fixed whichever sightings it takes: the camera, the
/// robot's flight model, the planned release and the priors.
struct Setting<'a> {
    camera: &'a PinholeCamera,
    flight: &'a FlightModel,
    planned: &'a BallState,
    priors: &'a FitPriors,
}

impl<'a> Setting<'a> {
    /// The least-squares problem of these sightings.
    fn problem<'p>(&'p self, sightings: &'p [Sighting]) -> Problem<'p, 'a> {
        Problem {
            setting: self,
            sightings,
        }
    }
}

/// The least-squares problem: whitened residuals of the sightings and the
/// priors.
struct Problem<'p, 'a> {
    setting: &'p Setting<'a>,
    sightings: &'p [Sighting],
}

impl Problem<'_, '_> {
    /// Where the fitted flight images at each sighting's time (`None` for a
    /// ball behind the camera).
    fn predicted(&self, p: &Params) -> Vec<Option<[f64; 2]>> {
        let model = with_drag(self.setting.flight, p.drag);
        let radius = self.setting.flight.radius;
        let (h, mut t, mut s) = (1e-3, 0.0, p.state());
        self.sightings
            .iter()
            .map(|sight| {
                while t + h <= sight.t {
                    s = model.step(&s, h);
                    t += h;
                }
                let at = model.step(&s, sight.t - t);
                self.setting.camera.sphere_centroid(&at.pos, radius)
            })
            .collect()
    }

    /// Each sighting's distance from where the flight images it (px).
    fn pixel_errors(&self, p: &Params) -> Vec<f64> {
        self.predicted(p)
            .iter()
            .zip(self.sightings)
            .map(|(q, s)| {
                q.map_or(f64::INFINITY, |q| {
                    (q[0] - s.centroid[0]).hypot(q[1] - s.centroid[1])
                })
            })
            .collect()
    }

    fn residuals(&self, p: &Params) -> Option<DVector<f64>> {
        let pr = self.setting.priors;
        let mut r = Vec::with_capacity(2 * self.sightings.len() + N_PARAMS);
        for (q, s) in self.predicted(p).iter().zip(self.sightings) {
            let q = (*q)?;
            r.push((q[0] - s.centroid[0]) / pr.pixel);
            r.push((q[1] - s.centroid[1]) / pr.pixel);
        }
        let d_pos = p.pos - self.setting.planned.pos;
        let way = self.setting.planned.vel.normalize();
        let along = d_pos.dot(&way);
        let across = (d_pos - way * along) / pr.position_across;
        r.push(along / pr.position);
        let d_vel = (p.vel - self.setting.planned.vel) / pr.velocity;
        let d_spin = (p.omega - self.setting.planned.omega) / pr.spin;
        r.extend(across.iter().chain(d_vel.iter()).chain(d_spin.iter()));
        r.push((p.drag - 1.0) / pr.drag);
        Some(DVector::from_vec(r))
    }
}

/// Levenberg–Marquardt from `start`, with a forward-difference Jacobian.
fn least_squares(problem: &Problem, start: Params, unknowns: Unknowns) -> Option<Params> {
    let steps = unknowns.steps();
    let mut p = start;
    let mut r = problem.residuals(&p)?;
    let mut lambda = 1e-3;
    for _ in 0..30 {
        let mut jac = DMatrix::zeros(r.len(), steps.len());
        for (column, &(k, h)) in steps.iter().enumerate() {
            let rk = problem.residuals(&p.with(k, p.get(k) + h))?;
            jac.set_column(column, &((rk - &r) / h));
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r;
        let cost = r.norm_squared();
        let mut improved = false;
        for _ in 0..8 {
            let damped = &jtj + DMatrix::from_diagonal(&jtj.diagonal()) * lambda;
            let Some(delta) = damped.cholesky().map(|c| c.solve(&(-&jtr))) else {
                lambda *= 10.0;
                continue;
            };
            let trial = steps
                .iter()
                .zip(delta.iter())
                .fold(p, |q, (&(k, _), d)| q.with(k, q.get(k) + d));
            match problem.residuals(&trial).filter(|_| trial.drag >= 0.0) {
                Some(rt) if rt.norm_squared() < cost => {
                    let gain = cost - rt.norm_squared();
                    (p, r, lambda) = (trial, rt, (lambda * 0.3).max(1e-9));
                    improved = gain > 1e-10 * cost.max(1.0);
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        if !improved {
            break;
        }
    }
    Some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brain::knowledge::flight_model;
    use crate::plant::BallKind;
    use nalgebra::Matrix3;
    use rand::{RngExt, SeedableRng};

    /// The seed table's overhead camera, looking straight down, image
    /// right along the table.
    fn camera() -> PinholeCamera {
        let rotation = Matrix3::identity();
        PinholeCamera::from_pose(640, 480, 40.0, Vector3::new(0.815, 0.0, 2.0), rotation)
    }

    fn release() -> BallState {
        BallState {
            pos: Vector3::new(-0.22, 0.12, 0.72),
            vel: Vector3::new(3.37, -0.14, 1.67),
            omega: Vector3::new(0.0, -20.0, 0.0),
        }
    }

    /// Sightings of the flight from `truth` under `flight`, every frame,
    /// with Gaussian centroid noise, while in view and above `z_end`.
    fn sightings(truth: &BallState, flight: &FlightModel, noise_px: f64, z_end: f64) -> Vec<Sighting> {
        sightings_from(&camera(), truth, flight, noise_px, z_end)
    }

    /// [`sightings`] through `cam`.
    fn sightings_from(
        cam: &PinholeCamera,
        truth: &BallState,
        flight: &FlightModel,
        noise_px: f64,
        z_end: f64,
    ) -> Vec<Sighting> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut gauss = || {
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let (mut s, mut t, mut out) = (*truth, 0.0, Vec::new());
        let mut next = 0.0;
        while s.pos.z > z_end {
            if t >= next - 1e-9 && in_view(cam, &s.pos, flight.radius) {
                let c = cam.sphere_centroid(&s.pos, flight.radius).unwrap();
                out.push(Sighting {
                    t,
                    centroid: [c[0] + noise_px * gauss(), c[1] + noise_px * gauss()],
                });
                next = t + FRAME_STEP;
            }
            s = flight.step(&s, 1e-4);
            t += 1e-4;
        }
        out
    }

    /// Fits `seen` of the flight from `planned` and checks that it left
    /// `left_out` sightings out and sees the landing within 3 mm.
    fn fits_to_the_landing(cam: &PinholeCamera, planned: &BallState, seen: &[Sighting], left_out: usize) {
        let (nominal, z) = (flight_model(BallKind::Seed), 0.11);
        let cross_t = nominal.cross_descending(planned, z, 1e-3, 3.0).unwrap().1;
        let fit = fit_flight(cam, &nominal, planned, seen, cross_t, &FitPriors::default()).unwrap();
        assert_eq!(fit.left_out, left_out, "{fit:?}");
        let got = fit.crossing(&nominal, z).unwrap();
        let want = truth_crossing(planned, &nominal, z);
        assert!(
            (got[0] - want[0]).hypot(got[1] - want[1]) < 0.003,
            "{got:?} against {want:?}"
        );
    }

    fn truth_crossing(truth: &BallState, flight: &FlightModel, z: f64) -> [f64; 2] {
        let (c, _) = flight.cross_descending(truth, z, 1e-4, 3.0).unwrap();
        [c.pos.x, c.pos.y]
    }

    #[test]
    fn a_flight_released_late_and_with_more_drag_is_seen_where_it_truly_lands() {
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let nominal = flight_model(kind);
            let planned = release();
            // Released 15 ms late (farther along the swing and slower), in
            // 30 % thicker air.
            let truth = BallState {
                pos: planned.pos + Vector3::new(0.04, 0.0, 0.03),
                vel: planned.vel * 0.97,
                ..planned
            };
            let world = with_drag(&nominal, 1.3);
            let z = 0.11;
            let seen = sightings(&truth, &world, 0.1, z);
            let cross_t = nominal.cross_descending(&planned, z, 1e-3, 3.0).unwrap().1;
            let fit = fit_flight(
                &camera(),
                &nominal,
                &planned,
                &seen,
                cross_t,
                &FitPriors::default(),
            )
            .expect("a fit");
            let got = fit.crossing(&nominal, z).unwrap();
            let want = truth_crossing(&truth, &world, z);
            let err = (got[0] - want[0]).hypot(got[1] - want[1]);
            let planned_err = {
                let p = truth_crossing(&planned, &nominal, z);
                (p[0] - want[0]).hypot(p[1] - want[1])
            };
            assert!(
                err < 0.003,
                "{kind:?}: seen {got:?}, truly {want:?} ({err} m off; the plan {planned_err} m), {fit:?}"
            );
            assert!(
                planned_err > 0.015,
                "{kind:?}: the test's flight must differ from the plan"
            );
            assert_eq!(fit.left_out, 0);
        }
    }

    #[test]
    fn a_ping_pong_ball_spun_unlike_the_plan_is_seen_where_it_truly_lands() {
        let nominal = flight_model(BallKind::Pingpong);
        let planned = release();
        // The fingers rolled it off with 12 rad/s about the vertical: the
        // air's added mass curves it sideways.
        let truth = BallState {
            omega: planned.omega + Vector3::new(0.0, 0.0, 12.0),
            ..planned
        };
        let z = 0.11;
        let seen = sightings(&truth, &nominal, 0.1, z);
        let cross_t = nominal.cross_descending(&planned, z, 1e-3, 3.0).unwrap().1;
        let (cam, priors) = (camera(), FitPriors::default());
        let setting = Setting {
            camera: &cam,
            flight: &nominal,
            planned: &planned,
            priors: &priors,
        };
        let fit_as = |u| fit_flight_as(&setting, &seen, cross_t, u);
        assert_eq!(fit_as(Unknowns::Flight), None, "the spin must matter here");
        let fit = fit_flight(&cam, &nominal, &planned, &seen, cross_t, &priors).expect("a fit");
        let got = fit.crossing(&nominal, z).unwrap();
        let want = truth_crossing(&truth, &nominal, z);
        let err = (got[0] - want[0]).hypot(got[1] - want[1]);
        assert!(err < 0.003, "seen {got:?}, truly {want:?} ({err} m off), {fit:?}");
    }

    #[test]
    fn a_late_release_under_the_regulation_tables_high_camera_is_seen_where_it_lands() {
        let nominal = flight_model(BallKind::Seed);
        let cam = PinholeCamera::from_pose(640, 480, 40.0, Vector3::new(1.12, 0.0, 2.8), Matrix3::identity());
        let planned = BallState {
            pos: Vector3::new(-0.22, 0.0, 0.75),
            vel: Vector3::new(4.6, 0.0, 2.4),
            omega: Vector3::zeros(),
        };
        let z = 0.13;
        for late in [0.004, 0.008] {
            // The hand let go late: farther along the hand's path, and
            // slower (the arm brakes from its release instant: 2 % in 5 ms).
            let truth = BallState {
                pos: planned.pos + planned.vel * late,
                vel: planned.vel * (1.0 - 4.0 * late),
                ..planned
            };
            let seen = sightings_from(&cam, &truth, &nominal, 0.1, z);
            let cross_t = nominal.cross_descending(&planned, z, 1e-3, 3.0).unwrap().1;
            let fit =
                fit_flight(&cam, &nominal, &planned, &seen, cross_t, &FitPriors::default()).expect("a fit");
            let got = fit.crossing(&nominal, z).unwrap();
            let want = truth_crossing(&truth, &nominal, z);
            let err = (got[0] - want[0]).hypot(got[1] - want[1]);
            assert!(err < 0.003, "{late} s late: seen {got:?}, truly {want:?}");
            let p = truth_crossing(&planned, &nominal, z);
            assert!(
                (p[0] - want[0]).hypot(p[1] - want[1]) > 0.015,
                "the plan must be off"
            );
        }
    }

    #[test]
    fn sightings_after_the_ball_hits_a_rim_are_left_out() {
        let nominal = flight_model(BallKind::Seed);
        let planned = release();
        let z = 0.11;
        let mut seen = sightings(&planned, &nominal, 0.1, z + 0.02);
        // Bounced back up and towards the robot 20 mm above the rims.
        let cam = camera();
        let (bounce, tb) = nominal.cross_descending(&planned, z + 0.02, 1e-4, 3.0).unwrap();
        for k in 1..4 {
            let dt = k as f64 * FRAME_STEP;
            let p = bounce.pos + Vector3::new(-1.0, 0.0, 1.5) * dt;
            let c = cam.sphere_centroid(&p, nominal.radius).unwrap();
            seen.push(Sighting {
                t: tb + dt,
                centroid: c,
            });
        }
        fits_to_the_landing(&cam, &planned, &seen, 3);
    }

    #[test]
    fn a_wrong_blob_high_above_the_rims_is_set_aside() {
        let nominal = flight_model(BallKind::Seed);
        let planned = release();
        let z = 0.11;
        let mut seen = sightings(&planned, &nominal, 0.1, z);
        // Something else yellow, 40 px off, in two frames mid-flight.
        for k in [12, 20] {
            seen[k].centroid[0] += 40.0;
        }
        fits_to_the_landing(&camera(), &planned, &seen, 2);
    }

    #[test]
    fn too_few_sightings_give_no_fit() {
        let nominal = flight_model(BallKind::Seed);
        let planned = release();
        let seen = sightings(&planned, &nominal, 0.3, 0.11);
        assert!(
            fit_flight(
                &camera(),
                &nominal,
                &planned,
                &seen[..3],
                0.5,
                &FitPriors::default()
            )
            .is_none()
        );
    }
}
