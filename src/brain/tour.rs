//! The calibration's tour: at each place the hand shows its marker, which
//! of the arm's joint solutions it stands in (and at which whole turns of
//! each joint), chosen for the quickest tour from where the arm is,
//! through the places in their order, to the parking pose, where the
//! pick's reaches start. (Chosen one at a time,
//! each nearest the last, a tour could wander into another branch and end
//! a whole turn of joints 1 and 6 from the pick's: the first reach of a
//! regulation-table game then took 2.4 s to unwind it.)

use crate::brain::analytic_ik;
use crate::brain::clearance;
use crate::brain::control::Trajectory;
use crate::brain::kinematics::{self, Joints};
use crate::brain::knowledge::PARK_POSE;
use crate::brain::limits::Limits;
use nalgebra::Isometry3;
use std::cell::RefCell;
use std::collections::HashMap;

/// What a place left out costs (s): more than any tour's moves, so that a
/// place is left out only where no clear way leads through it.
const SKIP_COST: f64 = 100.0;

/// A tour may pass over at most this many places in a row.
const MAX_SKIPPED: usize = 2;

/// The quickest tour found to end at a place's candidate: its cost, the
/// joint angles it stands in there (the candidate turned by whole turns to
/// where the tour comes from), and the place and candidate before it
/// (`None`: it came from the start).
#[derive(Debug, Clone, Copy)]
struct Best {
    cost: f64,
    at: Joints,
    from: Option<(usize, usize)>,
}

/// How the tour moves: its clearance over the table and its speed.
#[derive(Debug, Clone, Copy)]
pub struct TourSpec<'a> {
    pub table_z: f64,
    /// Height (m) the arm keeps over the table, in and between the poses.
    pub clearance: f64,
    pub limits: &'a Limits,
    /// The share of the limits the moves use.
    pub speed_fraction: f64,
    /// The moves between places whose clearance earlier tours checked.
    pub known: Option<&'a RefCell<KnownMoves>>,
}

/// The moves between a tour's places (and from its last to the parking
/// pose) that a brain's tours have checked for clearance, kept for the
/// next tour: from another start (the encoders' reading of the same pose)
/// a tour stands at its places at the same angles, so it weighs the same
/// moves between them, and the check (the arm's kinematics every 0.02 rad)
/// is a sweep episode's 2 %. Moves from the start are checked every time
/// and not kept, so that the moves kept do not grow with the tours.
#[derive(Debug, Default)]
pub struct KnownMoves(HashMap<[u64; 14], bool>);

impl KnownMoves {
    /// How many moves are kept.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Whether the move from `a` to `b` keeps `spec`'s clearance, checked
    /// once.
    fn is_clear(&mut self, a: &Joints, b: &Joints, spec: &TourSpec) -> bool {
        let mut key = [0; 14];
        let values = a.iter().chain(b).chain([&spec.table_z, &spec.clearance]);
        for (k, v) in key.iter_mut().zip(values) {
            *k = v.to_bits();
        }
        *self
            .0
            .entry(key)
            .or_insert_with(|| clearance::move_is_clear(a, b, spec.table_z, spec.clearance))
    }
}

/// The joint solutions for `pose` that keep the arm `clearance` over the
/// table, each once (every angle within half a turn of 0): all of the
/// arm's (at most 8: shoulder, elbow and wrist each one way or the other),
/// in closed form ([`analytic_ik`]). 96 starts of the numerical inverse
/// kinematics, which this replaces, found the same solutions to 3e-9 rad
/// but missed one at 4 of the 16 places on the two tables, and took 1000
/// times as long (0.2 s a brain).
pub fn clear_solutions(pose: &Isometry3<f64>, table_z: f64, clearance: f64) -> Vec<Joints> {
    let mut found: Vec<Joints> = Vec::new();
    for q in analytic_ik::solutions(pose) {
        let new = found.iter().all(|f| max_difference(f, &q) > 1e-3);
        if new && clearance::lowest_point(&q, table_z) >= clearance {
            found.push(q);
        }
    }
    found
}

fn max_difference(a: &Joints, b: &Joints) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// `q` turned by whole turns, joint by joint, to the angles nearest `near`
/// within the joints' range. Each angle is `q`'s plus a whole number of
/// turns, so that its bits depend on `q` and that number alone, not on
/// `near`'s: tours from nearby starts then stand at the same angles and
/// weigh the same moves ([`KnownMoves`]).
pub fn nearest_turn(q: &Joints, near: &Joints) -> Joints {
    let (limit, turn) = (kinematics::JOINT_LIMIT, std::f64::consts::TAU);
    std::array::from_fn(|i| {
        let a = q[i] + turn * ((near[i] - q[i]) / turn).round();
        if a > limit {
            a - turn
        } else if a < -limit {
            a + turn
        } else {
            a
        }
    })
}

/// The quickest tour from `start` through one of `candidates[p]` at each
/// place `p`, in order, to the parking pose, every move clear of the
/// table: the joint angles it stands in. Each candidate is taken turned to
/// the angles nearest where the tour comes from, so that a move between
/// places never goes the long way round, and the way back to the parking
/// pose counts. A place with no candidate, or none that a clear move
/// reaches, is left out.
pub fn quickest(start: Joints, candidates: &[Vec<Joints>], spec: &TourSpec) -> Vec<Joints> {
    let n = candidates.len();
    let mut best: Vec<Vec<Best>> = Vec::with_capacity(n);
    for (p, here) in candidates.iter().enumerate() {
        let row = here
            .iter()
            .map(|q| {
                let reach =
                    |from: &Joints, cost: f64, skipped: usize, prev: Option<(usize, usize)>, bound: f64| {
                        let at = nearest_turn(q, from);
                        let cost = cost + move_time(from, &at, spec) + SKIP_COST * skipped as f64;
                        let known = spec.known.filter(|_| prev.is_some());
                        let cost = clear_or_infinite(cost, bound, from, &at, spec, known);
                        Best { cost, at, from: prev }
                    };
                let mut b = reach(&start, 0.0, p, None, f64::INFINITY);
                for (back, row) in best.iter().enumerate().skip(p.saturating_sub(MAX_SKIPPED + 1)) {
                    for (c, before) in row.iter().enumerate() {
                        let via = reach(&before.at, before.cost, p - back - 1, Some((back, c)), b.cost);
                        if via.cost < b.cost {
                            b = via;
                        }
                    }
                }
                b
            })
            .collect();
        best.push(row);
    }
    let mut last: Option<(f64, (usize, usize))> = None;
    let first = n.saturating_sub(MAX_SKIPPED + 1);
    for (p, row) in best.iter().enumerate().skip(first) {
        for (c, b) in row.iter().enumerate() {
            let bound = last.map_or(f64::INFINITY, |(cost, _)| cost);
            let home = move_time(&b.at, &PARK_POSE, spec);
            let cost = b.cost + home + SKIP_COST * (n - 1 - p) as f64;
            let cost = clear_or_infinite(cost, bound, &b.at, &PARK_POSE, spec, spec.known);
            if cost.is_finite() && cost < bound {
                last = Some((cost, (p, c)));
            }
        }
    }
    let mut poses = Vec::new();
    let mut at = last.map(|(_, pc)| pc);
    while let Some((p, c)) = at {
        poses.push(best[p][c].at);
        at = best[p][c].from;
    }
    poses.reverse();
    poses
}

/// How long the move from `a` to `b` takes (s), clear of the table or not.
fn move_time(a: &Joints, b: &Joints, spec: &TourSpec) -> f64 {
    Trajectory::fastest(*a, *b, spec.limits, spec.speed_fraction).map_or(f64::INFINITY, |t| t.duration)
}

/// A tour's `cost` through the move from `a` to `b`, or infinite where the
/// move comes closer to the table than the tour's clearance. A cost of
/// `bound` or more cannot make a quicker tour, so its move's clearance
/// (the costly part: the arm's kinematics every 0.02 rad) is not checked
/// and it counts as infinite. A move in `known` is checked there once.
fn clear_or_infinite(
    cost: f64,
    bound: f64,
    a: &Joints,
    b: &Joints,
    spec: &TourSpec,
    known: Option<&RefCell<KnownMoves>>,
) -> f64 {
    if cost >= bound {
        return f64::INFINITY;
    }
    let clear = match known {
        Some(known) => known.borrow_mut().is_clear(a, b, spec),
        None => clearance::move_is_clear(a, b, spec.table_z, spec.clearance),
    };
    if clear { cost } else { f64::INFINITY }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        let pi = std::f64::consts::PI;
        Limits {
            speed: [pi, pi, pi, 2.0 * pi, 2.0 * pi, 2.0 * pi],
            accel: [15.0; 6],
            torque: [56.0, 56.0, 28.0, 12.0, 12.0, 12.0],
            position: [(-2.0 * pi, 2.0 * pi); 6],
            finger: (-0.2, 1.5),
        }
    }

    /// Joint 1 at `a` (rad), the rest as parked.
    fn turned(a: f64) -> Joints {
        let mut q = PARK_POSE;
        q[0] = a;
        q
    }

    /// Nearest the last at each place, the tour would go 0.3, 0.8, 1.6
    /// and back to 0 (3.2 rad of joint 1); the quickest goes 0.3, -0.6,
    /// -0.7 and back (2.0 rad), whichever order the candidates come in.
    #[test]
    fn the_quickest_tour_counts_the_way_back_to_the_parking_pose() {
        let lim = limits();
        let spec = TourSpec {
            table_z: -10.0,
            clearance: 0.0,
            limits: &lim,
            speed_fraction: 0.9,
            known: None,
        };
        let places = [vec![0.3], vec![0.8, -0.6], vec![1.6, -0.7]];
        let expected: Vec<Joints> = [0.3, -0.6, -0.7].map(turned).to_vec();
        for reversed in [false, true] {
            let candidates: Vec<Vec<Joints>> = places
                .iter()
                .map(|p| {
                    let mut c: Vec<Joints> = p.iter().copied().map(turned).collect();
                    if reversed {
                        c.reverse();
                    }
                    c
                })
                .collect();
            let tour = quickest(PARK_POSE, &candidates, &spec);
            assert_eq!(tour.len(), expected.len());
            for (q, e) in tour.iter().zip(&expected) {
                assert!(max_difference(q, e) < 1e-12, "{tour:?}");
            }
        }
        // A place with no candidate is left out; one far off the table's
        // clearance too.
        let tour = quickest(PARK_POSE, &[vec![turned(0.3)], vec![], vec![turned(-0.7)]], &spec);
        assert_eq!(tour, vec![turned(0.3), turned(-0.7)]);
        let high = TourSpec {
            clearance: 20.0,
            ..spec
        };
        assert!(quickest(PARK_POSE, &[vec![turned(0.3)]], &high).is_empty());
    }
}
