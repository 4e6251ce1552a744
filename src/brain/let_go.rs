//! When the hand truly lets go, learned from watched flights.
//!
//! The fingers are commanded open the gripper's nominal latency before the
//! swing's release instant, but a real hand lets go a little late or early
//! (its fingers' friction, the ball's grip), by the same amount throw after
//! throw. At the release the arm is already decelerating at its limits, so
//! a hand 5 ms late throws 2 % slower and 1.4° higher: 9 cm short on the
//! regulation table's back row. A late let-go shows in the watched flight
//! as a velocity the plan did not have, and the brain's own model says
//! which: the same swing let go later in its imagined world. The
//! lateness that explains the fitted flight's velocity is learned; the
//! next swings open the fingers that much earlier (less [`MARGIN`]), and
//! the imagined hand lets go that much later. Which velocity a lateness
//! gives is what the brain's own model says of the same swing let go then
//! (its opening fingers touch the leaving ball for tens of milliseconds,
//! so no kinematic carry-on would do).

use crate::brain::ballistics::{BallState, FlightModel};
use crate::brain::observe::FlightFit;
use nalgebra::Vector3;

/// A swing is timed for the hand to let go this long (s) after its release
/// instant rather than at it, whatever lateness is believed: a hand early
/// by a tick lets go while the arm still accelerates, and the fingers
/// behind the ball push it aside (seen: 2–7 cm sideways on the seed
/// table's back row, with the belief 1 ms too late, and 2–5 cm with a hand
/// on time letting go on the instant), while a late one only throws a
/// little slower, which the twin expects. The readings scatter by about
/// 1 ms. A cup that the margin's lost speed puts out of reach is thrown at
/// with none.
pub const MARGIN: f64 = 0.002;

/// What the brain believes about its hand's let-go: one lateness estimate
/// per watched throw (s, against the nominal latency).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct LetGo {
    pub samples: Vec<f64>,
}

impl LetGo {
    /// The believed lateness (s): the median of the estimates, `None`
    /// before any.
    pub fn lateness(&self) -> Option<f64> {
        let mut s = self.samples.clone();
        s.sort_by(f64::total_cmp);
        match s.len() {
            0 => None,
            n if n % 2 == 1 => Some(s[n / 2]),
            n => Some(0.5 * (s[n / 2 - 1] + s[n / 2])),
        }
    }

    /// Adds one throw's estimate.
    pub fn learn(&mut self, lateness: f64) {
        self.samples.push(lateness);
    }
}

/// What a watched throw says about the let-go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateLetGo {
    /// How much later (s) than the plan expected the hand let go.
    pub late: f64,
    /// How far that moved the landing at the rims' height (x, y; m): where
    /// it came down less this is where a let-go on plan would have.
    pub shift: [f64; 2],
}

/// The imagined flight of the executed swing had the hand let go `late`
/// s later than the plan expected (0: the plan's own): its free flight
/// from `after` s after the release instant on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    pub late: f64,
    pub start: BallState,
    pub after: f64,
}

/// The lateness the plans probe besides their own (s): the Jaco's 0–10 ms
/// and some, either side of the belief. Each is a rollout of the whole
/// throw; with the plan's own they follow the velocity's kink at the
/// release instant, where the arm turns from speeding up to braking.
/// (Three, at −4, 6 and 12 ms, were tried: 1.6 s of CPU a throw against
/// 2.0 s, but the regulation table's games hit 30/43 from the fourth throw
/// against 30/36.)
pub const PROBES: [f64; 4] = [-0.004, 0.004, 0.008, 0.012];

/// `s` flown for `duration` s (never backwards) in steps of about `dt`.
fn fly(flight: &FlightModel, s: BallState, duration: f64, dt: f64) -> BallState {
    fly_between(flight, s, 0.0, duration.max(0.0), dt)
}

/// Steps of the comparisons' flights (s).
const STEP: f64 = 1e-3;

/// `s` at time `from` flown to time `to` (either way) in steps of about
/// `dt`: backwards, where it would have been had it been flying then.
fn fly_between(flight: &FlightModel, mut s: BallState, from: f64, to: f64, dt: f64) -> BallState {
    let n = ((to - from).abs() / dt).ceil() as usize;
    if n == 0 {
        return s;
    }
    let h = (to - from) / n as f64;
    for _ in 0..n {
        s = flight.step(&s, h);
    }
    s
}

/// `probes` from the earliest let-go to the latest.
fn by_lateness(probes: &[Probe]) -> Vec<Probe> {
    let mut probes = probes.to_vec();
    probes.sort_by(|a, b| a.late.total_cmp(&b.late));
    probes
}

/// The ball's state `at` s after the release instant (free flight, flown
/// back where the hand still held it) had the hand let go `late` s later
/// than the plan expected: between the neighbouring probes' flights, linear
/// in the lateness. `None` outside the probes.
pub fn state_at(flight: &FlightModel, probes: &[Probe], late: f64, at: f64) -> Option<BallState> {
    let probes = by_lateness(probes);
    let i = probes
        .windows(2)
        .position(|w| w[0].late <= late && late <= w[1].late)?;
    let (a, b) = (&probes[i], &probes[i + 1]);
    let u = (late - a.late) / (b.late - a.late);
    let sa = fly_between(flight, a.start, a.after, at, STEP);
    let sb = fly_between(flight, b.start, b.after, at, STEP);
    Some(BallState {
        pos: sa.pos.lerp(&sb.pos, u),
        vel: sa.vel.lerp(&sb.vel, u),
        omega: sa.omega.lerp(&sb.omega, u),
    })
}

/// How late the hand let go against the plan, from the flight fitted to
/// the watched throw (`fit`, its state `fit_after` s after the release
/// instant) and the imagined flights of the same swing let go at other
/// times (`probes`, the plan's own among them, `late` 0). The velocities
/// are compared once every flight is free; the lateness is where the
/// fitted velocity meets the probes' (linear between neighbours), never
/// before `earliest` (s against the plan): a hand cannot let go before it
/// is told, and the probes before that are let-gos through fingers not yet
/// clear, which push the ball aside (see `mjcf/realistic.toml`), so a
/// sideways miss would be read as an early hand and never corrected.
/// `None` beyond the probes, without the plan's own, or [`UNEXPLAINED`]
/// by any of them.
pub fn late_let_go(
    flight: &FlightModel,
    fit: &FlightFit,
    fit_after: f64,
    probes: &[Probe],
    rim_z: f64,
    earliest: f64,
) -> Option<LateLetGo> {
    let probes = by_lateness(probes);
    let compare_at = probes.iter().map(|p| p.after).fold(fit_after, f64::max) + STEP;
    let seen = fly(&fit.flight(flight), fit.start, compare_at - fit_after, STEP).vel;
    let mut line = Vec::with_capacity(probes.len());
    for p in &probes {
        let vel = fly(flight, p.start, compare_at - p.after, STEP).vel;
        let (land, _) = flight.cross_descending(&p.start, rim_z, STEP, 3.0)?;
        line.push(Knot {
            late: p.late,
            vel,
            land: land.pos,
        });
    }
    let own = line.iter().find(|k| k.late == 0.0)?.land;
    let floored = cut_before(&mut line, earliest)?;
    let (segment, along, off) = line
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let d = w[1].vel - w[0].vel;
            let s = match d.norm_squared() {
                n if n > 0.0 => ((seen - w[0].vel).dot(&d) / n).clamp(0.0, 1.0),
                _ => 0.0,
            };
            (i, s, (w[0].vel + d * s - seen).norm())
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))?;
    let last = line.len() - 2;
    log::debug!("let-go reading: segment {segment} along {along:.3} off {off:.4} m/s");
    if off > UNEXPLAINED || (segment == 0 && along == 0.0 && !floored) || (segment == last && along == 1.0) {
        return None;
    }
    let at = line[segment].lerp(&line[segment + 1], along);
    Some(LateLetGo {
        late: at.late,
        shift: [at.land.x - own.x, at.land.y - own.y],
    })
}

/// A fitted velocity this far (m/s) from every let-go's is no reading: the
/// ball was pushed (the fingers, a servo the twin does not have), not let
/// go at another time. 0.05 m/s moves a half-second flight's landing
/// 2.5 cm, several times what the watch's landings err by (90th
/// percentile 3.3 mm on the seed table, 6.7 mm on the regulation one).
/// Measured: clean readings 0.001–0.027 m/s off; pushed throws 0.05–0.13
/// m/s (seed table, game 18 of its sweep) and a long swing's first throw
/// 0.20 m/s, read 11.2 ms for a hand 7.0 ms late (regulation table, game
/// 16, seed 9018883062403043925: then 22 throws to clear it, now 10).
pub const UNEXPLAINED: f64 = 0.05;

/// One probe as the let-go reading sees it: its lateness, its velocity
/// once free, and where it comes down at the rims' height.
#[derive(Debug, Clone, Copy)]
struct Knot {
    late: f64,
    vel: Vector3<f64>,
    land: Vector3<f64>,
}

impl Knot {
    fn lerp(&self, other: &Knot, u: f64) -> Knot {
        Knot {
            late: self.late + u * (other.late - self.late),
            vel: self.vel.lerp(&other.vel, u),
            land: self.land.lerp(&other.land, u),
        }
    }
}

/// Cuts the probes' polyline (sorted by lateness) at `earliest`: whether
/// it was cut, so that its first knot is a bound and not the last probe.
/// `None` when fewer than two knots are left.
fn cut_before(line: &mut Vec<Knot>, earliest: f64) -> Option<bool> {
    // Within a nanosecond of a probe the floor is that probe: a belief of
    // a rounding error's size had put a knot on the plan's own, and the
    // zero-length segment between them read NaN.
    let i = line.iter().position(|k| k.late >= earliest - 1e-9)?;
    if i > 0 {
        let (a, b) = (line[i - 1], line[i]);
        if b.late > earliest + 1e-9 {
            line[i - 1] = a.lerp(&b, (earliest - a.late) / (b.late - a.late));
            line.drain(..i - 1);
        } else {
            line.drain(..i);
        }
    }
    (line.len() >= 2).then_some(i > 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::BallKind;

    /// A hand on a 0.5 m arm turning at 8 rad/s and braking at 60 rad/s²
    /// after the release instant, in the throw's vertical plane: an
    /// underhand throw leaving 29° up.
    fn carried_path(dt: f64, ticks: usize) -> Vec<Vector3<f64>> {
        (0..ticks)
            .map(|k| {
                let t = k as f64 * dt;
                let angle = 0.5 + 8.0 * t - 30.0 * t * t;
                Vector3::new(0.5 * angle.sin(), 0.0, 1.0 - 0.5 * angle.cos())
            })
            .collect()
    }

    fn let_go_at(path: &[Vector3<f64>], k: usize, dt: f64) -> BallState {
        BallState {
            pos: path[k],
            vel: (path[k + 1] - path[k - 1]) / (2.0 * dt),
            omega: Vector3::zeros(),
        }
    }

    #[test]
    fn a_flight_let_go_late_is_read_as_late_by_as_much() {
        let flight = crate::brain::knowledge::flight_model(BallKind::Seed);
        let dt = 1e-3;
        let path = carried_path(dt, 200);
        // The plan lets go at tick 2; it probes 4 ms earlier (clipped to
        // tick 1) to 12 ms later.
        let probe = |late_ticks: i64| Probe {
            late: late_ticks as f64 * dt,
            start: let_go_at(&path, (2 + late_ticks).max(1) as usize, dt),
            after: (2 + late_ticks).max(1) as f64 * dt,
        };
        let probes: Vec<Probe> = [-1, 0, 4, 8, 12].into_iter().map(probe).collect();
        // The hand let go at tick 9 (7 ms late). The fit's state is at the
        // plan's let-go: the true flight, as if it had been flying then
        // (the observer's back-extrapolation).
        let late = fitted(fly_back(&flight, let_go_at(&path, 9, dt), 7, dt));
        let seen = late_let_go(&flight, &late, 0.002, &probes, 0.0, f64::NEG_INFINITY).expect("an estimate");
        assert!((seen.late - 0.007).abs() < 5e-4, "{seen:?}");
        // The landing moves as the two let-gos' flights say.
        let land = |k: usize| {
            flight
                .cross_descending(&let_go_at(&path, k, dt), 0.0, dt, 3.0)
                .unwrap()
                .0
                .pos
        };
        let moved = land(9) - land(2);
        assert!(moved.norm() > 0.01, "{moved:?}");
        assert!(
            (seen.shift[0] - moved.x).hypot(seen.shift[1] - moved.y) < 2e-3,
            "{seen:?} against {moved:?}"
        );
        let on_time = late_let_go(
            &flight,
            &fitted(let_go_at(&path, 2, dt)),
            0.002,
            &probes,
            0.0,
            f64::NEG_INFINITY,
        )
        .expect("an estimate");
        assert!(on_time.late.abs() < 3e-4, "{on_time:?}");
        assert!(on_time.shift[0].hypot(on_time.shift[1]) < 1e-3, "{on_time:?}");
        // 20 ms late is beyond what it probed: no estimate.
        let far = fitted(fly_back(&flight, let_go_at(&path, 22, dt), 20, dt));
        assert_eq!(
            late_let_go(&flight, &far, 0.002, &probes, 0.0, f64::NEG_INFINITY),
            None
        );
    }

    /// Probes of a plan letting go at tick 3 of `path`: 2 ms early to
    /// 12 ms late.
    fn probes_about_tick_3(path: &[Vector3<f64>], dt: f64) -> Vec<Probe> {
        let probe = |late_ticks: i64| Probe {
            late: late_ticks as f64 * dt,
            start: let_go_at(path, (3 + late_ticks) as usize, dt),
            after: (3 + late_ticks) as f64 * dt,
        };
        [-2, 0, 4, 8, 12].into_iter().map(probe).collect()
    }

    #[test]
    fn a_let_go_is_never_read_before_the_earliest_the_hand_can_let_go() {
        let flight = crate::brain::knowledge::flight_model(BallKind::Seed);
        let dt = 1e-3;
        let path = carried_path(dt, 200);
        let probes = probes_about_tick_3(&path, dt);
        let read = |tick: usize, earliest: f64| {
            let fit = fitted(fly_back(&flight, let_go_at(&path, tick, dt), tick - 3, dt));
            late_let_go(&flight, &fit, 0.003, &probes, 0.0, earliest)
        };
        // A flight let go 1 ms early (tick 2) reads early without a floor,
        // and at the floor with one: the plan's own let-go, no shift.
        let fit = fitted(let_go_at(&path, 2, dt));
        let free = late_let_go(&flight, &fit, 0.002, &probes, 0.0, f64::NEG_INFINITY).expect("an estimate");
        assert!((free.late + 0.001).abs() < 3e-4, "{free:?}");
        let floored = late_let_go(&flight, &fit, 0.002, &probes, 0.0, 0.0).expect("an estimate");
        assert_eq!(floored.late, 0.0, "{floored:?}");
        assert!(floored.shift[0].hypot(floored.shift[1]) < 1e-9, "{floored:?}");
        // A floor between probes: an on-time flight reads there, moved as
        // a let-go that late would have moved it.
        let at_floor = read(3, 0.001).expect("an estimate");
        assert_eq!(at_floor.late, 0.001, "{at_floor:?}");
        let between = read(4, f64::NEG_INFINITY).expect("an estimate");
        let d = (at_floor.shift[0] - between.shift[0]).hypot(at_floor.shift[1] - between.shift[1]);
        assert!(d < 2e-3, "{at_floor:?} against {between:?}");
        // A floor a rounding error from a probe is that probe (a belief of
        // -2e-19 s had read NaN).
        for earliest in [-2e-19, 2e-19] {
            let at = late_let_go(&flight, &fit, 0.002, &probes, 0.0, earliest).expect("an estimate");
            assert!(at.late.abs() < 1e-12 && at.shift[0].is_finite(), "{at:?}");
        }
        // A flight later than the floor reads as it did without one.
        let late = read(10, 0.001).expect("an estimate");
        assert!((late.late - 0.007).abs() < 5e-4, "{late:?}");
    }

    #[test]
    fn a_flight_no_let_go_explains_is_no_reading() {
        let flight = crate::brain::knowledge::flight_model(BallKind::Seed);
        let dt = 1e-3;
        let path = carried_path(dt, 200);
        let probes = probes_about_tick_3(&path, dt);
        // The hand let go 5 ms late, and something pushed the ball
        // sideways: by a little, read as before; by more, no reading.
        let pushed = |by: f64| {
            let mut s = fly_back(&flight, let_go_at(&path, 8, dt), 5, dt);
            s.vel.y += by;
            late_let_go(&flight, &fitted(s), 0.003, &probes, 0.0, f64::NEG_INFINITY)
        };
        let nudged = pushed(0.5 * UNEXPLAINED).expect("an estimate");
        assert!((nudged.late - 0.005).abs() < 5e-4, "{nudged:?}");
        assert_eq!(pushed(2.0 * UNEXPLAINED), None);
    }

    #[test]
    fn the_state_between_probes_is_where_that_let_go_would_have_put_the_ball() {
        let flight = crate::brain::knowledge::flight_model(BallKind::Seed);
        let dt = 1e-3;
        let path = carried_path(dt, 200);
        let probe = |late_ticks: usize| Probe {
            late: (late_ticks as f64 - 2.0) * dt,
            start: let_go_at(&path, late_ticks, dt),
            after: late_ticks as f64 * dt,
        };
        let probes: Vec<Probe> = [1, 2, 6, 10, 14].into_iter().map(probe).collect();
        // On a probe: its own flight, flown back to the plan's let-go.
        let on = state_at(&flight, &probes, 0.004, 0.002).unwrap();
        let want = fly_back(&flight, let_go_at(&path, 6, dt), 4, dt);
        assert!((on.pos - want.pos).norm() < 1e-9 && (on.vel - want.vel).norm() < 1e-9);
        // Between two: within a millimetre and 2 cm/s of the let-go's own.
        let between = state_at(&flight, &probes, 0.006, 0.002).unwrap();
        let want = fly_back(&flight, let_go_at(&path, 8, dt), 6, dt);
        assert!((between.pos - want.pos).norm() < 1e-3, "{between:?} {want:?}");
        assert!((between.vel - want.vel).norm() < 0.02, "{between:?} {want:?}");
        // Beyond the probes: nothing.
        assert_eq!(state_at(&flight, &probes, 0.02, 0.002), None);
    }

    fn fly_back(flight: &FlightModel, mut s: BallState, ticks: usize, dt: f64) -> BallState {
        for _ in 0..ticks {
            s = flight.step(&s, -dt);
        }
        s
    }

    fn fitted(start: BallState) -> FlightFit {
        FlightFit {
            start,
            drag: 1.0,
            rms_px: 0.0,
            kept: 10,
            left_out: 0,
        }
    }

    #[test]
    fn the_belief_is_the_median_and_none_before_any_throw() {
        let mut l = LetGo::default();
        assert_eq!(l.lateness(), None);
        for x in [0.004, 0.03, 0.005] {
            l.learn(x);
        }
        assert_eq!(l.lateness(), Some(0.005));
    }
}
