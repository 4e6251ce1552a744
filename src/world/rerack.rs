//! League re-racks: at counts of cups left agreed before the game, the
//! people at the table move the cups still standing into the rules'
//! compact formation for that many ([`crate::layout::formation`]). Nobody
//! tells the robot; it has to see the rack change.

use crate::error::{Error, RerackProblem, Result};
use crate::layout::{FORMATION_COUNTS, formation};
use crate::world::World;
use crate::world::uncertainty;

/// The counts of cups left at which a game re-racks, checked against the
/// rules and the rack; largest first.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Reracks(Vec<usize>);

impl Reracks {
    /// Re-racks at `counts` cups left in a rack of `cups`: each must have a
    /// formation, be fewer than the rack's and be given once.
    pub fn new(counts: &[usize], cups: usize) -> Result<Reracks> {
        let mut checked: Vec<usize> = Vec::with_capacity(counts.len());
        for &count in counts {
            let reason = if !FORMATION_COUNTS.contains(&count) {
                Some(RerackProblem::NoFormation)
            } else if count >= cups {
                Some(RerackProblem::NotFewer { cups })
            } else if checked.contains(&count) {
                Some(RerackProblem::Repeated)
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(Error::Rerack { count, reason });
            }
            checked.push(count);
        }
        checked.sort_unstable_by(|a, b| b.cmp(a));
        Ok(Reracks(checked))
    }

    /// Whether the game re-racks when `left` cups are left.
    pub fn at(&self, left: usize) -> bool {
        self.0.contains(&left)
    }

    /// The counts, largest first.
    pub fn counts(&self) -> &[usize] {
        &self.0
    }
}

impl World {
    /// Re-racks the cups on the table: the `i`-th of them (in the world's
    /// order) goes to the formation's `i`-th spot for their count, moved by
    /// the world's cup jitter drawn for re-rack `index` of episode `seed`.
    /// Returns the rims' centres (x, y) in that order, or `None` (nothing
    /// moved) if the rules have no formation for the cups left.
    pub fn rerack(&mut self, seed: u64, index: u64) -> Result<Option<Vec<[f64; 2]>>> {
        let left = self.cups_left();
        let Some(spots) = formation(self.scene.layout.table, left.len()) else {
            return Ok(None);
        };
        let jitter = uncertainty::rerack_jitter(&self.scene.world, seed, index, left.len());
        let rims: Vec<[f64; 2]> = spots
            .iter()
            .zip(&jitter)
            .map(|(s, j)| [s[0] + j[0], s[1] + j[1]])
            .collect();
        for (&k, rim) in left.iter().zip(&rims) {
            uncertainty::place_cup(&mut self.scene, k, *rim)?;
        }
        self.scene.sim.forward()?;
        Ok(Some(rims))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn re_racks_need_a_formation_fewer_cups_than_the_rack_and_each_count_once() {
        let r = Reracks::new(&[3, 6], 10).unwrap();
        assert_eq!(r.counts(), [6, 3]);
        assert!(r.at(3) && !r.at(4));
        assert!(Reracks::default().counts().is_empty());
        let problem = |counts: &[usize], cups| match Reracks::new(counts, cups) {
            Err(Error::Rerack { count, reason }) => (count, reason),
            other => panic!("{other:?}"),
        };
        assert_eq!(problem(&[0], 6), (0, RerackProblem::NoFormation));
        assert_eq!(problem(&[5], 10), (5, RerackProblem::NoFormation));
        assert_eq!(problem(&[6, 3], 6), (6, RerackProblem::NotFewer { cups: 6 }));
        assert_eq!(problem(&[3, 3], 6), (3, RerackProblem::Repeated));
        let text = Reracks::new(&[5], 6).unwrap_err().to_string();
        assert!(
            text.contains("5 cups left") && text.contains("1, 2, 3, 4, 6"),
            "{text}"
        );
    }
}
