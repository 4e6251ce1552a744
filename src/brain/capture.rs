//! Where in a cup a throw should come down. A ball that passes the rim's
//! height on the rim's centre clears the far rim by more than the near one:
//! it comes down at an angle, so the near rim, which it passes over
//! first, is the closer call. The throws that enter touching neither rim
//! pass the rim's height within a window along the throw that is not
//! centred on the cup, and a throw aims at the window's middle, the point
//! from which the scatter has as far to go to either edge.
//!
//! In the throw's vertical plane, with the ball's centre crossing the
//! rim's height at `x` (along the throw, from the rim's centre) while
//! coming down at `θ` below the horizontal, and a cup's wall top from
//! `R − w` to `R`:
//! - the near rim: the path's distance from the wall top's inner corner is
//!   `(x + R − w) sin θ`, which must be at least the ball's radius `r`;
//! - the far rim: the ball's centre must reach the inner wall (`R − w − r`)
//!   below the rim's height, so `x ≤ R − w − r`.
//!
//! The window's middle is `r (1 / sin θ − 1) / 2` past the centre, whatever
//! the cup: 4.6 mm for the seed ball coming down at 47°, 3.5 mm for the
//! ping-pong ball at 48°. Measured before this aim (the regulation row of
//! 174 games, "A whole game" in the README): of the throws from the fourth
//! on, 60 of the 63 that missed came down 1.3–3.6 cm short of the centre,
//! while those up to 4 cm long went in.

use crate::layout::CupSpec;

/// The crossings of the rim's height (m along the throw from the rim's
/// centre, near edge first) of a ball of radius `radius` coming down at
/// `descent` rad below the horizontal into `cup` that touch neither rim.
/// Empty (the first above the second) where none does.
pub fn clean_window(cup: &CupSpec, radius: f64, descent: f64) -> (f64, f64) {
    let inner = cup.rim_radius - cup.wall;
    (radius / descent.sin() - inner, inner - radius)
}

/// How far past the rim's centre (m, along the throw) a ball of radius
/// `radius` coming down at `descent` rad should cross the rim's height:
/// the middle of [`clean_window`], which does not depend on the cup.
/// Nothing for a descent too shallow to say (under 10°).
pub fn past_centre(radius: f64, descent: f64) -> f64 {
    if descent < 10f64.to_radians() {
        return 0.0;
    }
    0.5 * radius * (1.0 / descent.sin() - 1.0)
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
                let (near, far) = clean_window(&cup, r, d);
                let past = past_centre(r, d);
                assert!((past - 0.5 * (near + far)).abs() < 1e-12);
                assert!(past > 0.0, "a descending ball aims past the centre");
            }
        }
        // Straight down, the window is centred.
        assert!(past_centre(0.025, std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // The seed ball at 47 degrees: 4.6 mm.
        assert!((past_centre(0.025, 47f64.to_radians()) - 0.0046).abs() < 1e-4);
        assert_eq!(past_centre(0.025, 0.1), 0.0);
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
}
