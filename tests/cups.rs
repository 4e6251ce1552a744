//! The cup detector against the simulator's ground truth (the cups' rim
//! sites): every cup of the rack found, no false cup, rim centres to a
//! fraction of a millimetre; a cup moved in the world found where it now is.
//!
//! Figures: `cargo test --release --test cups -- --nocapture` prints them.

use beerpong::brain::vision::CupConfig;
use beerpong::harness::evaluation::{CupSummary, CupsReport, cup_report};
use beerpong::plant::{BallKind, SEED_RACK_CUPS, Scene};
use beerpong::world::World;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// Checks one frame: every cup found, nothing else; returns the errors (mm).
fn all_found(report: &CupsReport, what: &str) -> Vec<f64> {
    assert_eq!(report.false_positives, 0, "{what}: false cups");
    assert_eq!(report.cups.len(), SEED_RACK_CUPS);
    report
        .cups
        .iter()
        .enumerate()
        .map(|(k, c)| {
            c.error_mm
                .unwrap_or_else(|| panic!("{what}: cup {k} at {:?} not found", c.truth))
        })
        .collect()
}

#[test]
fn every_cup_is_found_to_a_fraction_of_a_millimetre_whatever_the_balls() {
    // Measured (EGL and OSMesa alike): median 0.16 mm, worst 0.28 mm, no
    // cup missed, no false cup; 2 to 3 ms per frame. The cups are static,
    // so every seed sees the same rack; the balls (both kinds, on the
    // robot's side of the table) and the arm's home pose change around it.
    let cfg = CupConfig::default();
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = World::new(Scene::load(kind).unwrap()).with_camera().unwrap();
        let mut reports = Vec::new();
        for seed in 1000..1024 {
            let (report, _, _) = cup_report(&mut scene, seed, 640, 480, &cfg).unwrap();
            all_found(&report, &format!("{kind:?} seed {seed}"));
            reports.push(report);
        }
        let s = CupSummary::from_reports(&reports);
        println!(
            "{kind:?} ball, 640 x 480, {} frames: {} of {} cups found, {} false, median {:.2} mm, worst {:.2} mm, {:.1} ms per frame",
            s.frames,
            s.found,
            s.cups,
            s.false_positives,
            s.median_error_mm,
            s.worst_error_mm,
            s.median_detect_ms
        );
        // The issue asks for a median of at most 2 mm.
        assert!(
            s.median_error_mm <= 0.3,
            "{kind:?}: median {:.3} mm",
            s.median_error_mm
        );
        assert!(
            s.worst_error_mm <= 0.6,
            "{kind:?}: worst {:.3} mm",
            s.worst_error_mm
        );
    }
}

#[test]
fn cups_are_found_at_other_resolutions() {
    // Measured: worst 0.58 mm at 320 x 240, 0.23 mm at 1280 x 960.
    let mut scene = World::new(Scene::load(BallKind::Seed).unwrap())
        .with_camera()
        .unwrap();
    for (w, h, worst) in [(320, 240, 1.2), (1280, 960, 0.5)] {
        let (report, _, _) = cup_report(&mut scene, 7, w, h, &CupConfig::default()).unwrap();
        let errors = all_found(&report, &format!("{w} x {h}"));
        let max = errors.iter().cloned().fold(0.0, f64::max);
        println!("{w} x {h}: errors {errors:.2?} mm");
        assert!(max <= worst, "{w} x {h}: worst {max:.3} mm");
    }
}

#[test]
fn the_checks_alone_keep_only_the_real_cups() {
    // A hair-trigger Hough (a peak wherever a few points agree, peaks a few
    // millimetres apart) seeds some 70 candidates in and around the rack;
    // the fit and its checks must still end with the six cups.
    let cfg = CupConfig {
        min_votes: 0.05,
        min_separation: 0.1,
        ..CupConfig::default()
    };
    let mut scene = World::new(Scene::load(BallKind::Pingpong).unwrap())
        .with_camera()
        .unwrap();
    let (report, _, found) = cup_report(&mut scene, 3, 640, 480, &cfg).unwrap();
    let errors = all_found(&report, "hair trigger");
    assert_eq!(found.len(), SEED_RACK_CUPS);
    assert!(errors.iter().all(|e| *e <= 0.6), "{errors:?}");
}

/// A copy of the stock MJCF in `dir` with cup 0 (its bottom, walls and
/// sites) moved by (dx, dy); returns the seed-ball scene file.
fn mjcf_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf")
}

fn with_cup0_moved(dir: &Path, dx: f64, dy: f64) -> PathBuf {
    for entry in std::fs::read_dir(mjcf_dir()).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.join(entry.file_name())).unwrap();
    }
    let xml = std::fs::read_to_string(mjcf_dir().join("cups.xml")).unwrap();
    let mut moved = 0;
    let lines: Vec<String> = xml
        .lines()
        .map(|line| {
            if !line.contains("name=\"cup0_") {
                return line.to_owned();
            }
            moved += 1;
            let start = line.find(" pos=\"").unwrap() + 6;
            let end = start + line[start..].find('"').unwrap();
            let p: Vec<f64> = line[start..end].split(' ').map(|v| v.parse().unwrap()).collect();
            format!(
                "{}{} {} {}{}",
                &line[..start],
                p[0] + dx,
                p[1] + dy,
                p[2],
                &line[end..]
            )
        })
        .collect();
    // The bottom, 20 wall segments, the liquid and 2 sites.
    assert_eq!(moved, 24);
    std::fs::write(dir.join("cups.xml"), lines.join("\n")).unwrap();
    dir.join("scene.xml")
}

#[test]
fn a_cup_moved_in_the_world_is_found_where_it_now_is() {
    // Measured: the moved cup within 0.06 mm, the others within 0.34 mm.
    let cfg = CupConfig::default();
    let mut stock = World::new(Scene::load(BallKind::Seed).unwrap())
        .with_camera()
        .unwrap();
    let (before, _, _) = cup_report(&mut stock, 5, 640, 480, &cfg).unwrap();
    all_found(&before, "stock rack");

    let dir = tempfile::tempdir().unwrap();
    let mut scene =
        World::new(Scene::from_path(with_cup0_moved(dir.path(), -0.06, 0.0), BallKind::Seed).unwrap())
            .with_camera()
            .unwrap();
    let (after, _, found) = cup_report(&mut scene, 5, 640, 480, &cfg).unwrap();
    let errors = all_found(&after, "cup 0 moved");
    // The world moved (ground truth)...
    let truth = Vector3::from(after.cups[0].truth);
    assert!((truth - Vector3::new(1.44, 0.0, beerpong::layout::Table::Seed.cup().height)).norm() < 1e-9);
    // ... and the detector saw it move: 6 cm towards the robot, to 2 mm.
    assert!(errors[0] <= 0.5, "moved cup off by {:.2} mm", errors[0]);
    let shift =
        Vector3::from(after.cups[0].detected.unwrap()) - Vector3::from(before.cups[0].detected.unwrap());
    assert!(
        (shift - Vector3::new(-0.06, 0.0, 0.0)).norm() <= 2e-3,
        "detected shift {shift:?}"
    );
    // Nothing is left where the cup stood.
    assert!(
        found
            .iter()
            .all(|c| (c.rim_centre - Vector3::new(1.5, 0.0, 0.11)).norm() > 0.03)
    );
    assert!(errors.iter().all(|e| *e <= 0.6), "{errors:?}");
    let s = CupSummary::from_reports(&[after]);
    println!(
        "cup 0 moved 6 cm: {} of {} found, errors {errors:.2?} mm, {:.1} ms",
        s.found, s.cups, s.median_detect_ms
    );
}
