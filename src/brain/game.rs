//! A whole game, as the robot plays it: look at the table, pick a ball,
//! choose a target, throw, watch where the ball went, learn from it, and go
//! again until no cup is left or the throws are spent. Everything here
//! comes from the camera and the robot's own model.

use crate::brain::observe::SeenFlight;
use crate::brain::throw::SwingKind;
use nalgebra::Vector3;
use serde::Serialize;

/// One throw of a game, as the robot saw it.
#[derive(Debug, Clone, Serialize)]
pub struct ThrowRecord {
    /// The cup it aimed at: its name in the rack as the robot numbered it
    /// (the told rack's numbering, or as seen since the last re-rack).
    pub target: usize,
    /// The rim centre it believed the cup had.
    pub rim: [f64; 3],
    /// The point it aimed the throw at: the rim moved by what it learned,
    /// and past its centre into the clean window (`brain::capture`).
    pub aimed: [f64; 3],
    /// Where its camera saw the ball pass the rim's height, if it did.
    pub observed: Option<[f64; 2]>,
    /// How it saw the flight.
    pub seen: Option<SeenFlight>,
    /// Its clock at the planned release (s).
    pub release_time: f64,
    /// Which joints swung.
    pub swing: SwingKind,
}

/// A re-rack the robot saw: the rims as it named them afresh (the name is
/// the index), from the shooter's side.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RerackSeen {
    /// The throws it had made when it saw the rack changed.
    pub after_throws: usize,
    pub rims: Vec<[f64; 3]>,
}

/// Target choice: of the cups left, the one with the most neighbours left
/// within one and a half rim diameters (a near miss then lands in a
/// neighbour rather than on the table), and of those the nearest the robot
/// (a shorter throw scatters less). `None` once no cup is left.
pub fn choose_target(cups: &[Vector3<f64>], left: &[bool], rim_radius: f64) -> Option<usize> {
    rank_targets(cups, left, rim_radius).first().copied()
}

/// The cups left, best target first (see [`choose_target`]).
pub fn rank_targets(cups: &[Vector3<f64>], left: &[bool], rim_radius: f64) -> Vec<usize> {
    let reach = 3.0 * rim_radius;
    let neighbours = |k: usize| {
        (0..cups.len())
            .filter(|&j| j != k && left[j] && (cups[j] - cups[k]).xy().norm() <= reach)
            .count()
    };
    let mut ranked: Vec<usize> = (0..cups.len()).filter(|&k| left[k]).collect();
    ranked.sort_by(|&a, &b| {
        neighbours(b)
            .cmp(&neighbours(a))
            .then(cups[a].xy().norm().total_cmp(&cups[b].xy().norm()))
    });
    ranked
}

/// Misses in a row at one cup after which it goes to the back of the
/// ranking: a cup missed twice running is one whose flight the robot's
/// learning does not yet capture (its observation of the landing may be
/// off there), so it throws at the others first and learns from them.
pub const STUCK_AFTER: usize = 2;

/// `ranked` with the cups missed [`STUCK_AFTER`] times in a row or more
/// moved to the end, the order kept otherwise.
pub fn defer_stuck(ranked: &[usize], misses_in_a_row: &[usize]) -> Vec<usize> {
    let stuck = |k: &usize| misses_in_a_row.get(*k).is_some_and(|&m| m >= STUCK_AFTER);
    let (mut later, fresh): (Vec<usize>, Vec<usize>) = ranked.iter().partition(|k| stuck(k));
    let mut order = fresh;
    order.append(&mut later);
    order
}

/// What the robot learned from its throws: the mean error of where the
/// ball passed the rim's height against where it aimed, along the throw
/// and across it, each per metre of throw (drag the robot does not know
/// lengthens or shortens every throw in proportion to its range), as
/// TossingBot's residual on its physics model.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Residual {
    /// Mean error along the throw and across it (to the left), per metre.
    pub along: f64,
    pub across: f64,
    /// Throws it has seen.
    pub seen: usize,
}

/// Unit vectors along a throw from the base towards `p` and to its left.
fn throw_frame(p: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, f64) {
    let d = p.xy().norm().max(1e-6);
    let along = Vector3::new(p.x / d, p.y / d, 0.0);
    (along, Vector3::new(-along.y, along.x, 0.0), d)
}

/// One [`Residual`] per swing: each swing's joints bring their own servo
/// errors (the arm's swing is joints 2–4 alone, the long one every joint,
/// the wrists at twice the shoulder's speed), which a shared residual would
/// average across the rows each one throws at.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Residuals {
    pub arm: Residual,
    pub full: Residual,
    /// Every throw's (the air's share is the same for both swings).
    pub all: Residual,
}

impl Residuals {
    /// The residual for a swing of `kind`: its own once it has seen one,
    /// else every throw's.
    pub fn of(&self, kind: SwingKind) -> &Residual {
        let own = match kind {
            SwingKind::Arm => &self.arm,
            SwingKind::Full => &self.full,
        };
        if own.seen > 0 { own } else { &self.all }
    }

    /// Adds a throw of `kind` aimed at `aimed` that passed the rim's
    /// height at `seen`.
    pub fn learn(&mut self, kind: SwingKind, aimed: &Vector3<f64>, seen: [f64; 2]) {
        match kind {
            SwingKind::Arm => self.arm.learn(aimed, seen),
            SwingKind::Full => self.full.learn(aimed, seen),
        }
        self.all.learn(aimed, seen);
    }
}

impl Residual {
    /// Adds a throw aimed at `aimed` that passed the rim's height at `seen`.
    pub fn learn(&mut self, aimed: &Vector3<f64>, seen: [f64; 2]) {
        let (u, n, d) = throw_frame(aimed);
        let e = Vector3::new(seen[0] - aimed.x, seen[1] - aimed.y, 0.0);
        let k = self.seen as f64;
        self.along = (self.along * k + e.dot(&u) / d) / (k + 1.0);
        self.across = (self.across * k + e.dot(&n) / d) / (k + 1.0);
        self.seen += 1;
    }

    /// Where to aim so that a throw at `rim` lands on it, given the errors
    /// seen so far.
    pub fn aim_for(&self, rim: &Vector3<f64>) -> Vector3<f64> {
        let (u, n, d) = throw_frame(rim);
        rim - (u * self.along + n * self.across) * d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_is_the_cup_with_the_most_neighbours_then_the_nearest() {
        let v = |x: f64, y: f64| Vector3::new(x, y, 0.11);
        // A 3-2-1 rack: the middle row's cups and the back row's middle
        // have four neighbours each; the middle row is nearer.
        let cups = [
            v(1.5, 0.0),
            v(1.57, -0.04),
            v(1.57, 0.04),
            v(1.64, -0.08),
            v(1.64, 0.0),
            v(1.64, 0.08),
        ];
        let t = choose_target(&cups, &[true; 6], 0.04).unwrap();
        assert!(t == 1 || t == 2, "{t}");
        // The apex, one middle cup and a lone back corner left: the apex
        // and the middle cup have a neighbour each, the corner none.
        let left = [true, true, false, false, false, true];
        let t = choose_target(&cups, &left, 0.04).unwrap();
        assert_eq!(
            t, 0,
            "the apex and cup 1 have one neighbour each; the apex is nearer"
        );
        assert_eq!(choose_target(&cups, &[false; 6], 0.04), None);
    }

    #[test]
    fn a_cup_missed_twice_running_waits_until_the_others_are_thrown_at() {
        assert_eq!(defer_stuck(&[4, 1, 2, 0], &[0, 2, 1, 0, 3]), vec![2, 0, 4, 1]);
        assert_eq!(defer_stuck(&[3], &[0, 0, 0, 5]), vec![3]);
        assert_eq!(defer_stuck(&[2, 1], &[]), vec![2, 1]);
    }

    #[test]
    fn the_residual_moves_the_aim_against_the_error_in_proportion_to_range() {
        let mut r = Residual::default();
        // Two throws at 1.5 m landing 3 cm long.
        r.learn(&Vector3::new(1.5, 0.0, 0.11), [1.53, 0.0]);
        r.learn(&Vector3::new(1.5, 0.0, 0.11), [1.53, 0.0]);
        assert!((r.along - 0.02).abs() < 1e-12 && r.across.abs() < 1e-12);
        // At 1.6 m it aims 3.2 cm short.
        let aim = r.aim_for(&Vector3::new(1.6, 0.0, 0.11));
        assert!((aim.x - 1.568).abs() < 1e-12 && aim.y.abs() < 1e-12, "{aim}");
    }

    #[test]
    fn each_swing_learns_its_own_errors_from_every_throws_until_its_first() {
        let mut r = Residuals::default();
        let at = Vector3::new(2.0, 0.0, 0.11);
        r.learn(SwingKind::Arm, &at, [2.02, 0.0]);
        // No long swing yet: it starts from what every throw showed.
        assert_eq!(r.of(SwingKind::Full).along, r.arm.along);
        r.learn(SwingKind::Full, &at, [1.96, 0.0]);
        assert!((r.of(SwingKind::Full).along + 0.02).abs() < 1e-12);
        assert!((r.of(SwingKind::Arm).along - 0.01).abs() < 1e-12);
        assert!((r.all.along + 0.005).abs() < 1e-12);
    }
}
