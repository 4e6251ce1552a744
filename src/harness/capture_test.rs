//! The capture test (world side): a ball sent down into a cup so that its
//! centre crosses the rims' height at a chosen point, speed and descent,
//! and whether it comes to rest in that cup. A scan along the throw gives
//! the cup's capture window: where a throw may come down and still count,
//! rim touches included, which [`crate::brain::capture`]'s clean-entry
//! window (no rim touched) only bounds from inside.
//!
//! The ball is started a short flight before the crossing, found by flying
//! the scene's own flight model backwards from it, so that nothing but the
//! air acts on it until it reaches the rack; the crossing the world then
//! makes is measured and reported beside the one asked for.

use crate::brain::ballistics::BallState;
use crate::error::{Error, Result, ensure_argument};
use crate::harness::game::{FALLEN_Z, SETTLE_S, still_for};
use crate::plant::{Scene, check_cup};
use crate::world::scoring;
use nalgebra::Vector3;
use serde::Serialize;

/// How long before the crossing the ball starts (s): at 4–6 m/s it then
/// starts 0.4–0.6 m back along its path and about 0.3 m above the rims,
/// clear of every cup in front of the one it is sent to.
const LEAD_S: f64 = 0.1;
/// The longest a ball is followed after its start (s); it rests or falls
/// off as the referee says (`harness::game`).
const GIVE_UP_S: f64 = 3.0;

/// How the ball comes down through the rims' height: its speed there (m/s),
/// its path's angle below the horizontal (degrees) and its topspin (rad/s
/// about the throw's left axis: the ball's top turning forward; negative is
/// backspin).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Entry {
    pub speed: f64,
    pub descent_deg: f64,
    pub topspin_rad_s: f64,
}

impl Entry {
    fn check(&self) -> Result<()> {
        let Entry {
            speed,
            descent_deg: descent,
            topspin_rad_s: spin,
        } = *self;
        ensure_argument(
            speed.is_finite() && speed > 0.0 && speed <= 20.0,
            "speed",
            speed,
            "a speed at the rims in (0, 20] m/s",
        )?;
        ensure_argument(
            descent > 0.0 && descent <= 90.0,
            "descent",
            descent,
            "a descent below the horizontal in (0, 90] degrees",
        )?;
        ensure_argument(
            spin.is_finite() && spin.abs() <= 1000.0,
            "topspin",
            spin,
            "a spin within ±1000 rad/s",
        )
    }
}

/// One shot of the capture test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaptureReport {
    pub cup: usize,
    pub entry: Entry,
    /// The crossing asked for, from the rim's centre: along the throw (from
    /// the robot's base towards the cup) and to its left, m.
    pub along_m: f64,
    pub across_m: f64,
    /// The crossing the world made (the centre descending through the rim's
    /// height, before any contact), in the same frame; `None` if the ball
    /// touched something first.
    pub crossed_m: Option<[f64; 2]>,
    /// Whether the ball touched cup `cup` with its centre above the rim's
    /// height: a rim touched on the way in (a clean entry touches none).
    pub touched_rim: bool,
    /// Whether it came to rest in cup `cup`.
    pub captured: bool,
    /// The cup it came to rest in, if any.
    pub rested_in: Option<usize>,
}

/// The throw's frame at `rim`: along it from the robot's base (horizontal)
/// and to its left.
fn frame(rim: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let u = Vector3::new(rim.x, rim.y, 0.0).normalize();
    (u, Vector3::new(-u.y, u.x, 0.0))
}

/// Sends ball 0 of `scene` (reset first) into cup `cup`, its centre
/// crossing the rim's height `along` m past the rim's centre and `across`
/// m to the left, as `entry` says, and follows it until it rests.
pub fn capture_in(
    scene: &mut Scene,
    cup: usize,
    entry: Entry,
    along: f64,
    across: f64,
) -> Result<CaptureReport> {
    check_cup(cup, scene.ids.cups.len())?;
    entry.check()?;
    scene.reset()?;
    let rim = scene.sim.site_pose(scene.ids.cups[cup].rim).translation.vector;
    let (u, n) = frame(&rim);
    let descent = entry.descent_deg.to_radians();
    let crossing = BallState {
        pos: rim + u * along + n * across,
        vel: (u * descent.cos() - Vector3::z() * descent.sin()) * entry.speed,
        omega: n * entry.topspin_rad_s,
    };
    let start = fly_back(scene, &crossing);
    scene.place_ball(0, start.pos)?;
    scene.set_ball_velocity(0, start.vel);
    scene.set_ball_spin(0, start.omega);
    let followed = follow(scene, cup, rim.z)?;
    let crossed_m = followed.crossed.map(|p| [(p - rim).dot(&u), (p - rim).dot(&n)]);
    let rested_in = scoring::cup_containing(scene, &followed.rest);
    Ok(CaptureReport {
        cup,
        entry,
        along_m: along,
        across_m: across,
        crossed_m,
        touched_rim: followed.touched_rim,
        captured: rested_in == Some(cup),
        rested_in,
    })
}

/// The state [`LEAD_S`] before `crossing`, under the scene's own air and
/// gravity (its flight model flown backwards in 1 ms steps).
fn fly_back(scene: &Scene, crossing: &BallState) -> BallState {
    let flight = scene.flight_model();
    let dt = 1e-3;
    let steps = (LEAD_S / dt).round() as usize;
    (0..steps).fold(*crossing, |s, _| flight.step(&s, -dt))
}

/// What [`follow`] saw of the ball.
struct Followed {
    crossed: Option<Vector3<f64>>,
    touched_rim: bool,
    rest: Vector3<f64>,
}

/// Steps `scene` until ball 0 rests, falls off or [`GIVE_UP_S`] pass: where
/// it first descended through `rim_z` (if nothing touched it before), and
/// whether it touched cup `cup`'s rim (its centre above `rim_z`).
fn follow(scene: &mut Scene, cup: usize, rim_z: f64) -> Result<Followed> {
    let dt = scene.sim.model().timestep();
    let ball_geom = scene.ids.balls[0].geom;
    let cup_body = scene.sim.model().body(&crate::plant::equipment::cup_body(cup))?;
    let steps = (GIVE_UP_S / dt).ceil() as usize;
    let (mut crossed, mut touched_any, mut touched_rim) = (None, false, false);
    let mut before = scene.true_ball_position(0);
    let mut still = 0.0;
    for _ in 0..steps {
        scene.sim.step()?;
        let p = scene.true_ball_position(0);
        for (a, b) in scene.sim.contact_geoms() {
            let other = if a == ball_geom {
                b
            } else if b == ball_geom {
                a
            } else {
                continue;
            };
            touched_any = true;
            touched_rim |= p.z > rim_z && scene.sim.model().geom_body(other) == cup_body;
        }
        if crossed.is_none() && !touched_any && before.z >= rim_z && p.z < rim_z {
            let f = (before.z - rim_z) / (before.z - p.z);
            crossed = Some(before + (p - before) * f);
        }
        still = still_for(still, &before, &p, dt);
        before = p;
        if still >= SETTLE_S || p.z < FALLEN_Z {
            break;
        }
    }
    Ok(Followed {
        crossed,
        touched_rim,
        rest: before,
    })
}

/// [`capture_in`] at each crossing along the throw in `along`, `across` m
/// to the left.
pub fn scan(
    scene: &mut Scene,
    cup: usize,
    entry: Entry,
    along: &[f64],
    across: f64,
) -> Result<Vec<CaptureReport>> {
    along
        .iter()
        .map(|&x| capture_in(scene, cup, entry, x, across))
        .collect()
}

/// The crossings `from`, `from + step`, ... up to `to` (m), checked: a
/// finite range of at most 1000 shots.
pub fn crossings(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    let count = (to - from) / step;
    if !(from.is_finite() && to.is_finite() && step > 0.0 && (0.0..=1000.0).contains(&count)) {
        return Err(Error::InvalidArgument {
            name: "crossings",
            value: format!("from {from} to {to} step {step}"),
            expected: "from <= to, a step above 0, at most 1000 shots",
        });
    }
    Ok((0..=count.floor() as usize)
        .map(|i| from + step * i as f64)
        .collect())
}

/// The widest run of captured shots next to each other in `reports` (in
/// their order): the first and last crossing asked for. `None` if none
/// was captured.
pub fn window(reports: &[CaptureReport]) -> Option<(f64, f64)> {
    let mut best: Option<(usize, usize)> = None;
    let mut start = None;
    for (i, r) in reports.iter().enumerate() {
        match (r.captured, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                best = wider(best, (s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        best = wider(best, (s, reports.len() - 1));
    }
    best.map(|(a, b)| (reports[a].along_m, reports[b].along_m))
}

fn wider(best: Option<(usize, usize)>, run: (usize, usize)) -> Option<(usize, usize)> {
    match best {
        Some(b) if b.1 - b.0 >= run.1 - run.0 => Some(b),
        _ => Some(run),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shot(along: f64, captured: bool) -> CaptureReport {
        CaptureReport {
            cup: 0,
            entry: Entry {
                speed: 4.0,
                descent_deg: 45.0,
                topspin_rad_s: 0.0,
            },
            along_m: along,
            across_m: 0.0,
            crossed_m: None,
            touched_rim: false,
            captured,
            rested_in: None,
        }
    }

    #[test]
    fn the_window_is_the_widest_run_of_captures() {
        let shots: Vec<_> = [
            (0.0, false),
            (1.0, true),
            (2.0, false),
            (3.0, true),
            (4.0, true),
            (5.0, false),
        ]
        .iter()
        .map(|&(x, c)| shot(x, c))
        .collect();
        assert_eq!(window(&shots), Some((3.0, 4.0)));
        assert_eq!(window(&shots[..2]), Some((1.0, 1.0)));
        assert_eq!(window(&shots[3..5]), Some((3.0, 4.0)));
        assert_eq!(window(&[shot(0.0, false)]), None);
    }

    #[test]
    fn crossings_are_checked() {
        assert_eq!(crossings(0.0, 0.01, 0.005).unwrap().len(), 3);
        assert!(crossings(0.0, 1.0, 0.0).is_err());
        assert!(crossings(0.01, 0.0, 0.001).is_err());
        assert!(crossings(0.0, 10.0, 0.001).is_err());
        assert!(crossings(f64::NAN, 0.0, 0.001).is_err());
    }
}
