//! The equipment and the rules of the game, as every player knows them: the
//! tables, the cups and the racks, in nominal dimensions. The world builds
//! its scene from them (and then moves what it draws per episode); the brain
//! is told the same nominal layout. Neither reads the other.
//!
//! Frame: the UR3's base, on the table top (z = 0), x along the table
//! towards the cups; the near end of every table lies 0.10 m behind the
//! robot (seed, Fig. 4).

use serde::{Deserialize, Serialize};

/// The table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Table {
    /// The seed's 1.83 × 0.89 m table with its 80 mm cups.
    #[default]
    Seed,
    /// The regulation 8 × 2 ft (2.44 × 0.61 m) table with 16 oz cups.
    Regulation,
}

/// The rack of cups.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rack {
    /// Six cups, 3-2-1, apex towards the shooter (the seed's).
    #[default]
    Six,
    /// The regulation ten, 4-3-2-1, rims touching, apex towards the shooter.
    Ten,
    /// Six cups apart at seeded random spots on the far half of the table.
    Random,
}

/// A table's nominal dimensions (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TableSpec {
    pub length: f64,
    pub width: f64,
    /// x of the near end (behind the robot).
    pub near_end: f64,
    /// Height of the top above the floor.
    pub height: f64,
}

impl TableSpec {
    /// x of the far end.
    pub fn far_end(&self) -> f64 {
        self.near_end + self.length
    }

    /// x of the middle.
    pub fn middle(&self) -> f64 {
        self.near_end + 0.5 * self.length
    }
}

/// A cup's nominal dimensions (m): a frustum with thin walls.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CupSpec {
    /// Outer radius at the rim.
    pub rim_radius: f64,
    /// Outer radius at the base.
    pub base_radius: f64,
    pub height: f64,
    /// Wall thickness (the model's; a real cup's is about 0.5 mm, see
    /// `mjcf/contacts_*.xml`).
    pub wall: f64,
}

impl CupSpec {
    /// Inner radius at the rim: what a ball must pass.
    pub fn inner_rim_radius(&self) -> f64 {
        self.rim_radius - self.wall
    }
}

/// Gap between the back row's rims and the far edge (regulation: about
/// 25 mm; WPA/BPONG rules place the back row at the edge).
pub const BACK_ROW_GAP: f64 = 0.025;

/// Cups of a random rack.
pub const RANDOM_CUPS: usize = 6;

impl Table {
    pub fn spec(self) -> TableSpec {
        match self {
            Table::Seed => TableSpec {
                length: 1.83,
                width: 0.89,
                near_end: -0.10,
                height: 0.75,
            },
            Table::Regulation => TableSpec {
                length: 2.44,
                width: 0.61,
                near_end: -0.10,
                height: 0.75,
            },
        }
    }

    /// The cups played on this table.
    pub fn cup(self) -> CupSpec {
        match self {
            // The seed's cups: 0.08 m across, 0.11 m tall, straight.
            Table::Seed => CupSpec {
                rim_radius: 0.04,
                base_radius: 0.04,
                height: 0.11,
                wall: 0.003,
            },
            // 16 oz party cup: about 94 mm across the rim, 117 mm tall,
            // 66 mm across the base (issue 10; Solo's 16 oz datasheet).
            Table::Regulation => CupSpec {
                rim_radius: 0.047,
                base_radius: 0.033,
                height: 0.117,
                wall: 0.003,
            },
        }
    }

    /// The overhead camera's nominal mount: over the table's middle, high
    /// enough that the whole table fits a 40° (vertical) 4:3 view.
    pub fn overhead_camera(self) -> [f64; 3] {
        match self {
            Table::Seed => [0.815, 0.0, 2.0],
            // Half of 2.44 m plus margins over tan(25.9°), the half width of
            // the 4:3 view: 2.8 m.
            Table::Regulation => [1.12, 0.0, 2.8],
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Table::Seed => "seed",
            Table::Regulation => "regulation",
        }
    }
}

impl Rack {
    pub fn name(self) -> &'static str {
        match self {
            Rack::Six => "six",
            Rack::Ten => "ten",
            Rack::Random => "random",
        }
    }
}

/// A table and a rack on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Layout {
    pub table: Table,
    pub rack: Rack,
}

impl Layout {
    pub fn new(table: Table, rack: Rack) -> Layout {
        Layout { table, rack }
    }

    pub fn cup_count(&self) -> usize {
        match self.rack {
            Rack::Six | Rack::Random => 6,
            Rack::Ten => 10,
        }
    }

    /// The rack's spots (rim centres, x and y) as the rules lay them out; a
    /// random rack's cups start from the six-rack's spots and are moved by
    /// the world per episode.
    pub fn spots(&self) -> Vec<[f64; 2]> {
        match (self.table, self.rack) {
            (Table::Seed, Rack::Six | Rack::Random) => SEED_SIX.to_vec(),
            (_, Rack::Six | Rack::Random) => triangle(self.table, 3),
            (_, Rack::Ten) => triangle(self.table, 4),
        }
    }

    /// The rack the robot is told about: the spots, or nothing for a random
    /// rack (it must find the cups with its camera).
    pub fn told_rack(&self) -> Option<Vec<[f64; 2]>> {
        (self.rack != Rack::Random).then(|| self.spots())
    }

    /// The area a random rack's cups are drawn in (x range, |y| bound) and
    /// the least distance between their centres: the far half of the
    /// table, a cup's width plus 1 cm apart, clear of the edges.
    pub fn random_area(&self) -> ([f64; 2], f64, f64) {
        let (t, c) = (self.table.spec(), self.table.cup());
        let x = [t.middle(), t.far_end() - BACK_ROW_GAP - c.rim_radius];
        (x, 0.5 * t.width - c.rim_radius - 0.02, 2.0 * c.rim_radius + 0.01)
    }
}

/// The seed's 3-2-1 rack (its Fig. 4): apex at 1.5 m, rows 78 mm apart,
/// cups 90 mm apart in a row (1 cm between rims).
const SEED_SIX: [[f64; 2]; 6] = [
    [1.5, 0.0],
    [1.578, -0.045],
    [1.578, 0.045],
    [1.656, -0.09],
    [1.656, 0.0],
    [1.656, 0.09],
];

/// A triangle of `rows` rows with rims touching, apex towards the robot,
/// the back row `BACK_ROW_GAP` from the far edge; numbered from the apex,
/// row by row, from −y to +y.
fn triangle(table: Table, rows: usize) -> Vec<[f64; 2]> {
    let sizes: Vec<usize> = (1..=rows).collect();
    compact(table, &sizes)
}

/// Rows of `sizes` cups (front to back), each centred on the table's long
/// axis, rims touching: a row one cup wider or narrower than the next sits
/// in its gaps (√3/2 of a rim diameter behind), a row as wide one rim
/// diameter behind; the back row `BACK_ROW_GAP` from the far edge.
/// Numbered from the front, row by row, from −y to +y.
fn compact(table: Table, sizes: &[usize]) -> Vec<[f64; 2]> {
    let (t, c) = (table.spec(), table.cup());
    let d = 2.0 * c.rim_radius;
    let back = t.far_end() - BACK_ROW_GAP - c.rim_radius;
    let row_step = d * 3f64.sqrt() / 2.0;
    // Counted from the back, in steps of each kind, so that a triangle's
    // rows lie where `back - k row_step` puts them.
    let behind = |r: usize| {
        let nested = sizes[r..].windows(2).filter(|w| w[0] != w[1]).count();
        (
            nested as f64 * row_step,
            (sizes.len() - 1 - r - nested) as f64 * d,
        )
    };
    (0..sizes.len())
        .flat_map(|r| {
            let (nested, aligned) = behind(r);
            let x = back - nested - aligned;
            let n = sizes[r];
            (0..n).map(move |i| [round6(x), round6((i as f64 - (n - 1) as f64 / 2.0) * d)])
        })
        .collect()
}

/// The compact formation the league's re-rack rules put `count` cups in on
/// `table`, as `compact` lays it out: 6 a 3-2-1 triangle, 4 a diamond
/// (1-2-1), 3 a 2-1 triangle, 2 a line (one behind the other), 1 a cup at
/// the back row's centre; apex towards the shooter. `None`: the rules have
/// no formation for that many.
pub fn formation(table: Table, count: usize) -> Option<Vec<[f64; 2]>> {
    let sizes: &[usize] = match count {
        6 => &[1, 2, 3],
        4 => &[1, 2, 1],
        3 => &[1, 2],
        2 => &[1, 1],
        1 => &[1],
        _ => return None,
    };
    Some(compact(table, sizes))
}

/// The counts [`formation`] has a formation for.
pub const FORMATION_COUNTS: [usize; 5] = [1, 2, 3, 4, 6];

/// To the micrometre: rack spots that read well in the MJCF.
fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6 + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn racks_have_their_counts_and_rims_do_not_overlap() {
        for table in [Table::Seed, Table::Regulation] {
            for rack in [Rack::Six, Rack::Ten, Rack::Random] {
                let l = Layout::new(table, rack);
                let spots = l.spots();
                assert_eq!(spots.len(), l.cup_count());
                let d = 2.0 * table.cup().rim_radius;
                for (i, a) in spots.iter().enumerate() {
                    for b in &spots[i + 1..] {
                        let gap = (a[0] - b[0]).hypot(a[1] - b[1]);
                        // Spots are rounded to the micrometre.
                        assert!(gap >= d - 3e-6, "{table:?} {rack:?}: {a:?} {b:?}");
                    }
                    let t = table.spec();
                    assert!(a[0] + table.cup().rim_radius <= t.far_end() - BACK_ROW_GAP + 1e-9);
                    assert!(a[1].abs() + table.cup().rim_radius <= 0.5 * t.width);
                }
            }
        }
    }

    #[test]
    fn the_regulation_ten_has_its_back_row_at_the_edge_and_its_apex_in_front() {
        let s = Layout::new(Table::Regulation, Rack::Ten).spots();
        let far = Table::Regulation.spec().far_end();
        assert!((s[9][0] - (far - 0.025 - 0.047)).abs() < 1e-12);
        assert_eq!(s[0][1], 0.0);
        assert!(s[0][0] < s[1][0]);
        // Rims touching: neighbours one rim diameter apart.
        assert!(((s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]) - 0.094).abs() < 3e-6);
    }

    #[test]
    fn re_rack_formations_are_compact_centred_and_at_the_back() {
        for table in [Table::Seed, Table::Regulation] {
            let (c, far) = (table.cup(), table.spec().far_end());
            let d = 2.0 * c.rim_radius;
            for count in FORMATION_COUNTS {
                let f = formation(table, count).unwrap();
                assert_eq!(f.len(), count);
                let back = f.iter().map(|p| p[0]).fold(f64::MIN, f64::max);
                assert!(
                    (back + c.rim_radius - (far - BACK_ROW_GAP)).abs() < 1e-6,
                    "{count}"
                );
                assert!(f.iter().map(|p| p[1]).sum::<f64>().abs() < 1e-6, "centred: {f:?}");
                // The apex: alone in front, on the axis.
                assert_eq!(f[0][1], 0.0);
                assert!(f[1..].iter().all(|p| p[0] > f[0][0]), "{f:?}");
                // Rims touching: none overlap, each touches a neighbour.
                for (i, a) in f.iter().enumerate() {
                    let gaps = f.iter().enumerate().filter(|(j, _)| *j != i);
                    let nearest = gaps
                        .map(|(_, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
                        .fold(f64::MAX, f64::min);
                    assert!(
                        count == 1 || (nearest - d).abs() < 3e-6,
                        "{count}: {a:?} {nearest}"
                    );
                }
            }
            assert_eq!(formation(table, 6).unwrap(), triangle(table, 3));
            let diamond = formation(table, 4).unwrap();
            assert_eq!((diamond[0][1], diamond[3][1]), (0.0, 0.0));
            let line = formation(table, 2).unwrap();
            assert!((line[1][0] - line[0][0] - d).abs() < 3e-6 && line[1][1] == 0.0);
            for none in [0, 5, 7, 10] {
                assert!(formation(table, none).is_none(), "{none}");
            }
        }
    }

    #[test]
    fn a_random_rack_is_not_told() {
        assert!(Layout::new(Table::Seed, Rack::Random).told_rack().is_none());
        assert_eq!(Layout::default().told_rack().unwrap(), SEED_SIX.to_vec());
    }
}
