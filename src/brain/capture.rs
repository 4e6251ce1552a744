//! Where in a cup a throw should come down. A ball comes down at an angle,
//! so the window of crossings of the rim's height (along the throw, from
//! the rim's centre) that go in is not centred on the cup, and a throw aims
//! at the window's middle, the point from which the scatter has as far to
//! go to either edge. Which window depends on what the ball does on a rim
//! ([`RimContact`]).
//!
//! In the throw's vertical plane, with the ball's centre crossing the
//! rim's height at `x` while coming down at `θ` below the horizontal, and a
//! cup's wall top from `R − w` to `R`:
//! - a ball that bounces off a rim goes in only if it touches neither: the
//!   near rim's inner top corner must stay at least the ball's radius `r`
//!   from the path, `(x + R − w) sin θ ≥ r`, and its centre must reach the
//!   inner wall below the rim's height, `x ≤ R − w − r`. The window's middle
//!   is `r (1 / sin θ − 1) / 2` past the centre: 3.5 mm for the ping-pong
//!   ball at 48°.
//! - a ball that keeps no bounce goes in once its centre is over the cup
//!   when it meets the near rim's corner (the rim's friction stops its
//!   slide and it falls in), `x ≥ r cot θ − (R − w)`, up to a centre that
//!   comes down inside the far wall's inner corner, `x ≤ R − w`. The
//!   middle is `r cot θ / 2` past the centre: 11.7 mm for the seed ball at
//!   47°. The capture test measures the seed ball into a regulation cup at
//!   4.5 m/s and 47° going in from 22 mm short to 48 mm long, against this
//!   window's −20.7 to +44 mm (`tests/capture.rs`, "Contacts" in the
//!   README).
//!
//! Measured before any aim past the centre (the regulation row of 174
//! games, "A whole game" in the README): of the throws from the fourth on,
//! 60 of the 63 that missed came down 1.3–3.6 cm short of the centre, while
//! those up to 4 cm long went in.

use crate::layout::CupSpec;

/// What a ball does where it meets a rim, as its maker's numbers say
/// ([`crate::brain::knowledge::rim_contact`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RimContact {
    /// It bounces off (restitution well above zero): only a clean entry is
    /// sure to go in.
    Bounces,
    /// It keeps no bounce: meeting a rim from over the cup, it falls in.
    Dead,
}

/// The crossings of the rim's height (m along the throw from the rim's
/// centre, near edge first) of a ball of radius `radius` coming down at
/// `descent` rad below the horizontal into `cup` that touch neither rim.
/// Empty (the first above the second) where none does.
pub fn clean_window(cup: &CupSpec, radius: f64, descent: f64) -> (f64, f64) {
    let inner = cup.inner_rim_radius();
    (radius / descent.sin() - inner, inner - radius)
}

/// The crossings (as [`clean_window`]) that go in for a ball that meets
/// the rims as `contact` says.
pub fn window(cup: &CupSpec, radius: f64, descent: f64, contact: RimContact) -> (f64, f64) {
    match contact {
        RimContact::Bounces => clean_window(cup, radius, descent),
        RimContact::Dead => {
            let inner = cup.inner_rim_radius();
            (radius / descent.tan() - inner, inner)
        }
    }
}

/// How far past the rim's centre (m, along the throw) a ball of radius
/// `radius` coming down at `descent` rad should cross the rim's height:
/// the middle of its [`window`], which does not depend on the cup.
/// Nothing for a descent too shallow to say (under 10°).
pub fn past_centre(radius: f64, descent: f64, contact: RimContact) -> f64 {
    if descent < 10f64.to_radians() {
        return 0.0;
    }
    match contact {
        RimContact::Bounces => 0.5 * radius * (1.0 / descent.sin() - 1.0),
        RimContact::Dead => 0.5 * radius / descent.tan(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Table;

    #[test]
    fn the_aim_is_the_middle_of_the_clean_window_past_the_centre() {
        for table in [Table::Seed, Table::Regulation] {
            let cup = table.cup();
            for (r, deg) in [(0.025, 47.0), (0.020, 48.0), (0.025, 60.0), (0.020, 35.0)] {
                let d = f64::to_radians(deg);
                for contact in [RimContact::Bounces, RimContact::Dead] {
                    let (near, far) = window(&cup, r, d, contact);
                    let past = past_centre(r, d, contact);
                    assert!((past - 0.5 * (near + far)).abs() < 1e-12);
                    assert!(past > 0.0, "a descending ball aims past the centre");
                }
                assert_eq!(window(&cup, r, d, RimContact::Bounces), clean_window(&cup, r, d));
            }
        }
        for contact in [RimContact::Bounces, RimContact::Dead] {
            // Straight down, the window is centred.
            assert!(past_centre(0.025, std::f64::consts::FRAC_PI_2, contact).abs() < 1e-12);
            assert_eq!(past_centre(0.025, 0.1, contact), 0.0);
        }
        // The seed ball at 47 degrees: 4.6 mm for a clean entry, 11.7 mm
        // off the rims.
        let d = 47f64.to_radians();
        assert!((past_centre(0.025, d, RimContact::Bounces) - 0.0046).abs() < 1e-4);
        assert!((past_centre(0.025, d, RimContact::Dead) - 0.0117).abs() < 1e-4);
    }

    #[test]
    fn the_near_edge_is_where_the_ball_just_clears_the_near_rim() {
        let cup = Table::Regulation.cup();
        let (r, d) = (0.025, 47f64.to_radians());
        let (near, _) = clean_window(&cup, r, d);
        // The path through (near, 0) at `d` below the horizontal passes the
        // near wall's inner top corner at exactly the ball's radius.
        let corner = -(cup.rim_radius - cup.wall);
        let distance = (near - corner) * d.sin();
        assert!((distance - r).abs() < 1e-12);
    }

    #[test]
    fn a_dead_ball_goes_in_from_over_the_near_corner_to_the_far_one() {
        let cup = Table::Regulation.cup();
        let (r, d) = (0.025, 47f64.to_radians());
        let (near, far) = window(&cup, r, d, RimContact::Dead);
        // At the near edge the centre is right over the near wall's inner
        // corner when it is the ball's radius above it.
        let corner = -cup.inner_rim_radius();
        assert!((near - r / d.tan() - corner).abs() < 1e-12);
        assert!((far - cup.inner_rim_radius()).abs() < 1e-12);
        // It is wider than the clean entry at both ends.
        let (clean_near, clean_far) = clean_window(&cup, r, d);
        assert!(near < clean_near && far > clean_far);
    }
}
