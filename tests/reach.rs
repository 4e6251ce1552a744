//! How far the UR3 can throw within its joint speed limits, computed from
//! the robot's own kinematics (`brain::reach`), against what the tables'
//! back rows need.

use beerpong::brain::knowledge::{Knowledge, flight_model};
use beerpong::brain::reach::{ReleaseRules, design_long_release, fastest_release, long_carry, needed_speed};
use beerpong::brain::throw::LONG_RELEASE;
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

/// The long throw's release (`throw::LONG_RELEASE`, every joint swinging)
/// is as good as the design search finds again, within 2 cm of carry; from
/// it the seed ball carries past the regulation rack's farthest rim, the
/// ping-pong ball not even to its apex (the robot would have to stand
/// closer). The carries are printed for the README.
#[test]
fn the_long_release_is_the_designs_best_and_carries_the_seed_ball_past_the_regulation_rack() {
    let limits = Knowledge::load(BallKind::Seed).unwrap().limits;
    let rules = ReleaseRules::default();
    let e = LONG_RELEASE.elevation_deg.to_radians();
    let table = Table::Regulation;
    let rim_z = table.cup().height;
    let spots = Layout::new(table, Rack::Ten).spots();
    let carry = |ball| {
        let c = long_carry(&LONG_RELEASE.pose, e, &flight_model(ball), &limits, rim_z, &rules).unwrap();
        eprintln!(
            "{ball:?} on the regulation table: the long release carries {c:.3} m; rows at {:.3}, {:.3}, {:.3}, {:.3} m",
            spots[0][0], spots[1][0], spots[3][0], spots[6][0]
        );
        c
    };
    let seed = carry(BallKind::Seed);
    let farthest = spots.iter().map(|s| s[0].hypot(s[1])).fold(0.0, f64::max);
    assert!(seed > farthest + 0.01, "{seed} against {farthest}");
    let pingpong = carry(BallKind::Pingpong);
    assert!(pingpong < spots[0][0], "{pingpong}");
    let (best, pose) = design_long_release(
        e,
        &flight_model(BallKind::Seed),
        &limits,
        rim_z,
        &rules,
        (20_000, 6),
    );
    let p = beerpong::brain::kinematics::grip_position(&LONG_RELEASE.pose);
    eprintln!("the search's best: {best:.3} m from {pose:?}; the stored pose releases at {p:.3?}");
    assert!(best < seed + 0.02, "the search found {best:.3} m from {pose:?}");
}
