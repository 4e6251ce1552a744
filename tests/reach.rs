//! How far the UR3 can throw within its joint speed limits, computed from
//! the robot's own kinematics (`brain::reach`), against what the tables'
//! back rows need.

use beerpong::brain::knowledge::{Knowledge, flight_model};
use beerpong::brain::reach::{fastest_release, needed_speed};
use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::BallKind;
use nalgebra::Vector3;

/// The fastest release any swing could reach at each elevation, against the
/// release speed the farthest cup of each table's ten-rack needs from
/// there; printed for the README.
fn margins(ball: BallKind, table: Table) -> Vec<(f64, f64, f64)> {
    let k = Knowledge::for_layout(ball, Layout::new(table, Rack::Ten)).unwrap();
    let flight = flight_model(ball);
    let cup = table.cup();
    let back = Layout::new(table, Rack::Ten).spots()[6];
    let target = Vector3::new(back[0], 0.0, cup.height);
    (2..=12)
        .map(|e| {
            let elevation = (e as f64 * 5.0).to_radians();
            let (available, q) = fastest_release(elevation, &k.limits, 20_000, 0.3);
            let from = beerpong::brain::kinematics::grip_position(&q);
            let needed = needed_speed(&flight, &from, &target, elevation);
            eprintln!(
                "{ball:?} {table:?}: elevation {:>2}°: available {available:.2} m/s, needed {needed:.2} m/s from ({:.2}, {:.2}, {:.2})",
                e * 5,
                from.x,
                from.y,
                from.z
            );
            (elevation, available, needed)
        })
        .collect()
}

/// The seed table's back rows are within what the limits allow for both
/// balls, and the regulation back row for the seed ball; the ping-pong ball
/// on the regulation table is printed, not asserted: the search (20 000
/// poses) finds no release fast enough (README, "Tables and racks").
#[test]
fn the_limits_allow_releases_faster_than_the_back_rows_need() {
    for (ball, table, reachable) in [
        (BallKind::Seed, Table::Seed, true),
        (BallKind::Pingpong, Table::Seed, true),
        (BallKind::Seed, Table::Regulation, true),
        (BallKind::Pingpong, Table::Regulation, false),
    ] {
        let m = margins(ball, table);
        let best = m.iter().map(|(_, a, n)| a - n).fold(f64::MIN, f64::max);
        eprintln!("{ball:?} {table:?}: best margin {best:.2} m/s");
        if reachable {
            assert!(
                best > 0.2,
                "{ball:?} on the {table:?} table: margin {best:.2} m/s"
            );
        }
    }
}
