//! The names a player gives the cups of a rack, as the robot sees it from
//! the shooter's side: by row from the front (nearest the robot) and by
//! side within a row. The robot stands at x = 0 looking along +x with z up,
//! so its left is +y. Names are worked out from where the cups stand, so a
//! re-rack (named afresh by [`crate::brain::rack`]) renames them.

/// Most rows and most cups in a row that have names (the ten-rack's 4-3-2-1).
const MOST_ROWS: usize = 4;
const MOST_IN_ROW: usize = 4;

/// The rows' names, front to back, for a rack of that many rows.
fn row_names(rows: usize) -> &'static [&'static str] {
    match rows {
        1 => &["front"],
        2 => &["front", "back"],
        3 => &["front", "middle", "back"],
        _ => &["front", "second", "third", "back"],
    }
}

/// The places' names in a row of `n` cups, left to right (a single cup's
/// row needs no place).
fn place_names(n: usize) -> &'static [&'static str] {
    match n {
        1 => &[""],
        2 => &["left", "right"],
        3 => &["left", "centre", "right"],
        _ => &["left", "centre left", "centre right", "right"],
    }
}

/// Each cup's name (indexed as `rims`, x and y of the rim centres), or
/// `None` where the cups do not stand in rows the names cover (a random
/// rack: only numbers then). Cups within a rim radius of each other along
/// the table share a row: a compact rack's rows are at least √3/2 of a rim
/// diameter apart, the camera's scatter a few millimetres.
pub fn cup_names(rims: &[[f64; 2]], rim_radius: f64) -> Option<Vec<String>> {
    if rims.is_empty() {
        return None;
    }
    let mut order: Vec<usize> = (0..rims.len()).collect();
    order.sort_by(|&a, &b| rims[a][0].total_cmp(&rims[b][0]));
    let mut rows: Vec<Vec<usize>> = Vec::new();
    for k in order {
        match rows.last_mut() {
            Some(row) if rims[k][0] - rims[row[0]][0] < rim_radius => row.push(k),
            _ => rows.push(vec![k]),
        }
    }
    if rows.len() > MOST_ROWS || rows.iter().any(|r| r.len() > MOST_IN_ROW) {
        return None;
    }
    let mut names = vec![String::new(); rims.len()];
    let row_names = row_names(rows.len());
    for (row, row_name) in rows.iter_mut().zip(row_names) {
        // Left first: largest y.
        row.sort_by(|&a, &b| rims[b][1].total_cmp(&rims[a][1]));
        for (&k, place) in row.iter().zip(place_names(row.len())) {
            names[k] = format!("{row_name} {place}").trim_end().to_owned();
        }
    }
    Some(names)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{Layout, Rack, Table, formation};

    fn names(table: Table, rack: Rack) -> Vec<String> {
        let l = Layout::new(table, rack);
        cup_names(&l.spots(), table.cup().rim_radius).unwrap()
    }

    #[test]
    fn the_six_rack_is_named_by_row_and_side_with_left_at_plus_y() {
        for table in [Table::Seed, Table::Regulation] {
            let n = names(table, Rack::Six);
            let want = [
                "front",
                "middle right",
                "middle left",
                "back right",
                "back centre",
                "back left",
            ];
            assert_eq!(n, want, "{table:?}");
            // Cup 2 stands at +y: the shooter's left.
            assert!(Layout::new(table, Rack::Six).spots()[2][1] > 0.0);
        }
    }

    #[test]
    fn the_ten_rack_has_four_rows_and_every_name_once() {
        let n = names(Table::Regulation, Rack::Ten);
        assert_eq!(n[0], "front");
        assert_eq!(n[1..3], ["second right", "second left"]);
        assert_eq!(n[3..6], ["third right", "third centre", "third left"]);
        assert_eq!(
            n[6..],
            ["back right", "back centre right", "back centre left", "back left"]
        );
    }

    #[test]
    fn a_re_rack_renames_and_a_random_rack_has_no_names() {
        let r = Table::Seed.cup().rim_radius;
        let diamond = cup_names(&formation(Table::Seed, 4).unwrap(), r).unwrap();
        assert_eq!(diamond, ["front", "middle right", "middle left", "back"]);
        let line = cup_names(&formation(Table::Seed, 2).unwrap(), r).unwrap();
        assert_eq!(line, ["front", "back"]);
        // Names follow positions, not indices: a shuffled list, a few mm off.
        let mut six = Layout::default().spots();
        six.swap(0, 5);
        six[1][0] += 0.004;
        let n = cup_names(&six, r).unwrap();
        assert_eq!(
            (n[0].as_str(), n[5].as_str(), n[1].as_str()),
            ("back left", "front", "middle right")
        );
        // Six cups in a column: more rows than names.
        let column: Vec<[f64; 2]> = (0..6).map(|i| [1.0 + 0.1 * i as f64, 0.0]).collect();
        assert!(cup_names(&column, r).is_none());
        assert!(cup_names(&[], r).is_none());
    }
}
