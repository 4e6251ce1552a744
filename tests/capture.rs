//! The cups' capture window in the world (`harness::capture_test`): the
//! crossings of the rims' height that the brain aims into
//! (`brain::capture::clean_window`) go in without touching a rim, with
//! either ball; and the seed ball, which keeps no bounce, goes in across
//! the wider window of a ball that keeps no bounce (from `r cot θ − (R − w)`
//! to `R − w`), and not from 6 mm past its far edge.
//! `cargo test --release --test capture -- --nocapture` prints the scans.

use beerpong::brain::capture;
use beerpong::brain::knowledge;
use beerpong::harness::capture_test::{self, CaptureReport, Entry};
use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::{BallKind, Scene};

/// The regulation table's back corner and the seed table's back middle of
/// the ten rack (the world's numbering): each with cups in front of it.
fn back_cup(table: Table) -> usize {
    match table {
        Table::Seed => 7,
        Table::Regulation => 9,
    }
}

fn entry(speed: f64, descent_deg: f64) -> Entry {
    Entry {
        speed,
        descent_deg,
        topspin_rad_s: 0.0,
    }
}

fn scan(ball: BallKind, table: Table, entry: Entry, along: &[f64]) -> Vec<CaptureReport> {
    let mut scene = Scene::load_layout(ball, Layout::new(table, Rack::Ten)).unwrap();
    let shots = capture_test::scan(&mut scene, back_cup(table), entry, along, 0.0).unwrap();
    for s in &shots {
        println!(
            "{ball:?} {table:?} {:+.1} mm: {}{}",
            s.along_m * 1e3,
            if s.captured { "in" } else { "out" },
            if s.touched_rim { " (touched the rim)" } else { "" }
        );
    }
    shots
}

/// Crossings 2 mm and more inside `(near, far)`, 2 mm apart.
fn inside((near, far): (f64, f64)) -> Vec<f64> {
    capture_test::crossings(near + 0.002, far - 0.002, 0.002).unwrap()
}

/// The clean window goes in and touches no rim.
fn clean_entries_go_in(ball: BallKind, table: Table, entry: Entry) {
    let radius = knowledge::flight_model(ball).radius;
    let window = capture::clean_window(&table.cup(), radius, entry.descent_deg.to_radians());
    let shots = scan(ball, table, entry, &inside(window));
    let bad: Vec<_> = shots.iter().filter(|s| !s.captured || s.touched_rim).collect();
    assert!(
        bad.is_empty(),
        "{ball:?} {table:?}: clean window {window:?}: {bad:?}"
    );
}

#[test]
fn both_balls_go_in_clean_across_the_clean_window() {
    clean_entries_go_in(BallKind::Seed, Table::Regulation, entry(4.5, 47.0));
    clean_entries_go_in(BallKind::Seed, Table::Seed, entry(4.0, 47.0));
    clean_entries_go_in(BallKind::Pingpong, Table::Seed, entry(4.0, 48.0));
}

/// The seed ball goes in across the no-bounce window, touching the rims
/// where the clean window ends, and not from 6 mm past its far edge.
fn the_seed_ball_goes_in_off_the_rims(table: Table, entry: Entry) {
    let ball = BallKind::Seed;
    let radius = knowledge::flight_model(ball).radius;
    let descent = entry.descent_deg.to_radians();
    let (near, far) = capture::window(&table.cup(), radius, descent, capture::RimContact::Dead);
    let shots = scan(ball, table, entry, &inside((near, far)));
    let out: Vec<f64> = shots.iter().filter(|s| !s.captured).map(|s| s.along_m).collect();
    assert!(
        out.is_empty(),
        "{table:?}: window {near:.4} to {far:.4}; out at {out:?}"
    );
    let clean = capture::clean_window(&table.cup(), radius, descent);
    let off_rims = shots
        .iter()
        .filter(|s| s.along_m < clean.0 || s.along_m > clean.1);
    assert!(off_rims.clone().count() >= 10);
    assert!(
        off_rims.clone().all(|s| s.touched_rim),
        "outside the clean window a rim is touched"
    );
    let beyond = capture_test::crossings(far + 0.006, far + 0.010, 0.002).unwrap();
    let shots = scan(ball, table, entry, &beyond);
    assert!(
        shots.iter().all(|s| !s.captured),
        "{table:?}: the world captures more than 6 mm past the far wall's inner corner {far:.4}"
    );
}

#[test]
fn the_seed_ball_goes_in_off_the_rims_of_a_regulation_cup() {
    the_seed_ball_goes_in_off_the_rims(Table::Regulation, entry(4.5, 47.0));
}

#[test]
fn the_seed_ball_goes_in_off_the_rims_of_a_seed_cup() {
    the_seed_ball_goes_in_off_the_rims(Table::Seed, entry(4.0, 47.0));
}

#[test]
fn nonsense_shots_are_refused_with_what_is_wrong() {
    let mut scene = Scene::load_layout(BallKind::Seed, Layout::new(Table::Seed, Rack::Six)).unwrap();
    let good = entry(4.0, 47.0);
    for (entry, name) in [
        (Entry { speed: -1.0, ..good }, "speed"),
        (
            Entry {
                speed: f64::NAN,
                ..good
            },
            "speed",
        ),
        (
            Entry {
                descent_deg: 0.0,
                ..good
            },
            "descent",
        ),
        (
            Entry {
                descent_deg: 91.0,
                ..good
            },
            "descent",
        ),
        (
            Entry {
                topspin_rad_s: f64::INFINITY,
                ..good
            },
            "topspin",
        ),
    ] {
        match capture_test::capture_in(&mut scene, 0, entry, 0.0, 0.0) {
            Err(beerpong::Error::InvalidArgument { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{entry:?}: {other:?}"),
        }
    }
    assert!(matches!(
        capture_test::capture_in(&mut scene, 6, good, 0.0, 0.0),
        Err(beerpong::Error::UnknownCup { cup: 6, count: 6 })
    ));
    assert!(capture_test::crossings(0.0, 0.01, -0.001).is_err());
}
