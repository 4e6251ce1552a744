//! The rack as the robot keeps track of it through a game, from its looks
//! at the table alone: the names it gave the cups (the told rack's
//! numbering, or as it first saw them), where it last saw each, and which
//! have been missing. A cup that was hit is simply missing at the next
//! look. A re-rack nobody told it of shows as rims where none of its cups
//! stood, or a cup it saw taken standing again; once two looks in a row
//! agree on it, the robot names the rack afresh as it sees it, from the
//! shooter's side ([`rack_as_seen`]).

use crate::brain::perception::{pair_rims, rack_as_seen};
use crate::brain::vision::DetectedCup;
use crate::error::Result;
use nalgebra::Vector3;

/// Looks in a row a cup must be missing from to count as taken away: a
/// cup the detector missed in one look is not taken for gone.
const GONE_AFTER: u32 = 2;

/// Most looks at one time before a change is believed even though no two
/// in a row agreed.
const MOST_LOOKS: usize = 4;

/// The rack the robot remembers.
#[derive(Debug, Clone)]
pub struct RackMemory {
    /// Each named cup's rim centre: where it was last seen (or told).
    rims: Vec<Vector3<f64>>,
    /// Whether it has been seen (a told spot holds only to `search_radius`).
    sighted: Vec<bool>,
    /// Looks in a row it has been missing from.
    missing: Vec<u32>,
    /// How far a cup seen may seem to move between looks (the detector's
    /// scatter) and still be taken for itself.
    track_radius: f64,
    /// How far from its told spot a cup not yet seen may be found.
    search_radius: f64,
}

/// The rack as one look shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct RackView {
    /// Each named cup's rim centre (where seen, else where last seen).
    pub rims: Vec<Vector3<f64>>,
    /// Whether it was seen: standing (a cup not seen is not aimed at).
    pub present: Vec<bool>,
    /// Whether the rack was named afresh at this look.
    pub renamed: bool,
}

impl RackMemory {
    /// The rack told (empty: a rack it must find; its first look names it),
    /// with the radii of [`RackMemory`]'s fields.
    pub fn told(rims: Vec<Vector3<f64>>, track_radius: f64, search_radius: f64) -> RackMemory {
        let n = rims.len();
        RackMemory {
            rims,
            sighted: vec![false; n],
            missing: vec![0; n],
            track_radius,
            search_radius,
        }
    }

    /// The cups' names it has given (as many as the rack it remembers).
    pub fn len(&self) -> usize {
        self.rims.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rims.is_empty()
    }

    /// Takes `look`s (each a frame and the rims found in it) until it is
    /// sure of the rack: a look that shows the rack remembered, less cups
    /// not seen, is taken at once; one that shows it changed is taken when
    /// the next look agrees with it (or after `MOST_LOOKS`), and the rack
    /// is named afresh. Returns the last look's frame and the view.
    pub fn look<F>(
        &mut self,
        mut look: impl FnMut() -> Result<(F, Vec<DetectedCup>)>,
    ) -> Result<(F, RackView)> {
        let (mut frame, mut seen) = look()?;
        for _ in 1..MOST_LOOKS {
            if let Some(view) = self.same(&seen) {
                return Ok((frame, view));
            }
            let (next_frame, next) = look()?;
            let agreed = self.agree(&seen, &next);
            (frame, seen) = (next_frame, next);
            if agreed {
                break;
            }
        }
        Ok((frame, self.rename(&seen)))
    }

    /// The view if `seen` is the rack remembered less cups not seen (every
    /// rim a cup of it, no cup gone standing again), remembered.
    fn same(&mut self, seen: &[DetectedCup]) -> Option<RackView> {
        let radius = |k: usize| {
            if self.sighted[k] {
                self.track_radius
            } else {
                self.search_radius
            }
        };
        let pairs = pair_rims(&self.rims, seen, radius);
        let all_rims_paired = pairs.iter().flatten().count() == seen.len();
        let back = (0..pairs.len()).any(|k| pairs[k].is_some() && self.missing[k] >= GONE_AFTER);
        if self.is_empty() || !all_rims_paired || back {
            return None;
        }
        for (k, p) in pairs.iter().enumerate() {
            match p {
                Some(i) => (self.rims[k], self.sighted[k], self.missing[k]) = (seen[*i].rim_centre, true, 0),
                None => self.missing[k] += 1,
            }
        }
        Some(RackView {
            rims: self.rims.clone(),
            present: pairs.iter().map(Option::is_some).collect(),
            renamed: false,
        })
    }

    /// Whether two looks show the same rims (each within the track radius
    /// of one of the other's).
    fn agree(&self, a: &[DetectedCup], b: &[DetectedCup]) -> bool {
        let rims: Vec<Vector3<f64>> = a.iter().map(|c| c.rim_centre).collect();
        let pairs = pair_rims(&rims, b, |_| self.track_radius);
        a.len() == b.len() && pairs.iter().all(Option::is_some)
    }

    /// Names the rack afresh as `seen` shows it.
    fn rename(&mut self, seen: &[DetectedCup]) -> RackView {
        let renamed = !self.is_empty();
        *self = RackMemory {
            sighted: vec![true; seen.len()],
            missing: vec![0; seen.len()],
            rims: rack_as_seen(seen),
            ..*self
        };
        RackView {
            rims: self.rims.clone(),
            present: vec![true; seen.len()],
            renamed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brain::perception::tests::rim;

    /// The seed's 3-2-1 rack, as told.
    fn six() -> RackMemory {
        let spots = crate::layout::Layout::default().spots();
        let rims = spots.iter().map(|s| Vector3::new(s[0], s[1], 0.11)).collect();
        RackMemory::told(rims, 0.02, 0.15)
    }

    /// The rims of `spots`, each moved by `(dx, dy)`, but those of `not`.
    fn seen(spots: &[[f64; 2]], d: [f64; 2], not: &[usize]) -> Vec<DetectedCup> {
        (0..spots.len())
            .filter(|k| !not.contains(k))
            .map(|k| rim(spots[k][0] + d[0], spots[k][1] + d[1]))
            .collect()
    }

    /// Takes scripted looks; panics if it wants more than given.
    fn looks(rack: &mut RackMemory, script: Vec<Vec<DetectedCup>>) -> (usize, RackView) {
        let mut script = script.into_iter();
        let mut taken = 0;
        let (_, view) = rack
            .look(|| {
                taken += 1;
                Ok(((), script.next().expect("one look too many")))
            })
            .unwrap();
        (taken, view)
    }

    #[test]
    fn a_hit_cup_is_missing_and_a_cup_missed_in_one_look_is_not_gone() {
        let spots = crate::layout::Layout::default().spots();
        let mut rack = six();
        // First look: every cup 5 mm off its told spot.
        let (n, v) = looks(&mut rack, vec![seen(&spots, [0.005, 0.0], &[])]);
        assert_eq!((n, v.present, v.renamed), (1, vec![true; 6], false));
        assert_eq!(v.rims[3], Vector3::new(spots[3][0] + 0.005, spots[3][1], 0.11));
        // Cup 4 hit: missing, nothing renamed, one look.
        let (n, v) = looks(&mut rack, vec![seen(&spots, [0.005, 0.0], &[4])]);
        assert_eq!((n, v.renamed), (1, false));
        assert_eq!(v.present, [true, true, true, true, false, true]);
        // Cup 1 missed by the detector once, then seen again: still cup 1.
        let (_, v) = looks(&mut rack, vec![seen(&spots, [0.005, 0.0], &[1, 4])]);
        assert!(!v.present[1] && !v.renamed);
        let (n, v) = looks(&mut rack, vec![seen(&spots, [0.006, 0.001], &[4])]);
        assert_eq!((n, v.renamed, v.rims.len()), (1, false, 6));
        assert!(v.present[1] && !v.present[4]);
    }

    #[test]
    fn a_re_rack_is_named_afresh_once_two_looks_agree() {
        let spots = crate::layout::Layout::default().spots();
        let mut rack = six();
        looks(&mut rack, vec![seen(&spots, [0.0; 2], &[])]);
        looks(&mut rack, vec![seen(&spots, [0.0; 2], &[0, 1, 2])]);
        // Re-racked into a 2-1 triangle at the back.
        let triangle = crate::layout::formation(crate::layout::Table::Seed, 3).unwrap();
        let after = seen(&triangle, [0.0; 2], &[]);
        let (n, v) = looks(&mut rack, vec![after.clone(), after.clone()]);
        assert_eq!((n, v.renamed, v.present), (2, true, vec![true; 3]));
        // Named from the shooter's side: the apex first.
        assert_eq!(v.rims[0].x, triangle[0][0]);
        assert_eq!(rack.len(), 3);
        // A first look that a second does not agree with: a third decides.
        let mut rack = six();
        looks(&mut rack, vec![seen(&spots, [0.0; 2], &[])]);
        let script = vec![seen(&triangle, [0.0; 2], &[1]), after.clone(), after.clone()];
        let (n, v) = looks(&mut rack, script);
        assert_eq!((n, v.rims.len(), v.renamed), (3, 3, true));
        // The next look shows the new rack: nothing renamed.
        let (n, v) = looks(&mut rack, vec![seen(&triangle, [0.0; 2], &[0])]);
        assert_eq!((n, v.renamed, v.present), (1, false, vec![false, true, true]));
    }

    #[test]
    fn a_cup_gone_that_stands_again_is_a_change_and_a_rack_not_told_is_named_as_seen() {
        let spots = crate::layout::Layout::default().spots();
        let mut rack = six();
        looks(&mut rack, vec![seen(&spots, [0.0; 2], &[])]);
        for _ in 0..2 {
            looks(&mut rack, vec![seen(&spots, [0.0; 2], &[5])]);
        }
        // Cup 5 gone two looks; a cup stands on its spot again (and 0 is
        // gone): re-racked onto the old spots.
        let again = seen(&spots, [0.0; 2], &[0]);
        let (n, v) = looks(&mut rack, vec![again.clone(), again]);
        assert_eq!((n, v.renamed, v.rims.len()), (2, true, 5));
        // A rack not told: its first look names it, without a rename.
        let mut rack = RackMemory::told(Vec::new(), 0.02, 0.15);
        let first = seen(&spots, [0.0; 2], &[]);
        let (n, v) = looks(&mut rack, vec![first.clone(), first]);
        assert_eq!((n, v.renamed, v.rims.len()), (2, false, 6));
    }
}
