//! Axis-aligned bounding boxes in the world frame (named as `parry` and
//! `rapier` name theirs).

use nalgebra::Vector3;

/// An axis-aligned box: every point with `mins <= p <= maxs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub mins: Vector3<f64>,
    pub maxs: Vector3<f64>,
}

impl Aabb {
    /// The smallest box holding every sphere (centre, radius); `None` for none.
    pub fn around_spheres(spheres: impl IntoIterator<Item = (Vector3<f64>, f64)>) -> Option<Aabb> {
        spheres.into_iter().fold(None, |acc, (c, r)| {
            let s = Aabb {
                mins: c.add_scalar(-r),
                maxs: c.add_scalar(r),
            };
            Some(match acc {
                None => s,
                Some(a) => Aabb {
                    mins: a.mins.inf(&s.mins),
                    maxs: a.maxs.sup(&s.maxs),
                },
            })
        })
    }

    /// Distance (m) from `p` to the box; 0 inside it.
    pub fn distance_to(&self, p: &Vector3<f64>) -> f64 {
        let below = self.mins - p;
        let above = p - self.maxs;
        below.sup(&above).sup(&Vector3::zeros()).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_holds_its_spheres_and_measures_distance_from_outside() {
        let b = Aabb::around_spheres([
            (Vector3::new(0.0, 0.0, 0.0), 1.0),
            (Vector3::new(3.0, 0.0, 0.0), 0.5),
        ])
        .unwrap();
        assert_eq!(b.mins, Vector3::new(-1.0, -1.0, -1.0));
        assert_eq!(b.maxs, Vector3::new(3.5, 1.0, 1.0));
        assert_eq!(b.distance_to(&Vector3::new(1.0, 0.5, 0.0)), 0.0);
        assert!((b.distance_to(&Vector3::new(6.5, 5.0, 0.0)) - 5.0).abs() < 1e-12);
        assert!((b.distance_to(&Vector3::new(0.0, 0.0, -3.0)) - 2.0).abs() < 1e-12);
        assert!(Aabb::around_spheres([]).is_none());
    }
}
