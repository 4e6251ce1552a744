//! The brain is blind to the world's truth: a change made in the world's
//! files only changes the outcome the way it would for a real robot. The
//! world is loaded from a modified copy of `mjcf/`; the brain keeps its own
//! files (`brain_*.xml`, `brain_rack.xml`) and nominal constants.

mod common;
use beerpong::brain::ballistics::{BallState, FlightModel};
use beerpong::brain::knowledge;
use beerpong::brain::throw::Planner;
use beerpong::harness::landing::Descent;
use beerpong::harness::play::{self, PlayReport, TrajectoryRow};
use beerpong::plant::{BallKind, Scene};
use beerpong::world::World;
use common::{world_with, world_with_moved_camera};
use nalgebra::Vector3;
use std::path::Path;

fn episode(scene_file: &Path, kind: BallKind, seed: u64, target: usize) -> PlayReport {
    let scene = Scene::from_path(scene_file, kind).unwrap();
    let mut world = World::new(scene).with_camera().unwrap();
    play::episode(&mut world, Planner::Model, seed, target).unwrap()
}

/// Where a trajectory first comes down through height `z`.
fn crossing(rows: &[TrajectoryRow], z: f64) -> Vector3<f64> {
    rows.windows(2)
        .find_map(|w| {
            let (a, b) = (Vector3::from(w[0].pos), Vector3::from(w[1].pos));
            (a.z >= z && b.z < z).then(|| a + (b - a) * ((a.z - z) / (a.z - b.z)))
        })
        .expect("the ball comes down through rim height")
}

fn predicted_crossing(model: &FlightModel, row: &TrajectoryRow, z: f64) -> Vector3<f64> {
    let s = BallState {
        pos: Vector3::from(row.pos),
        vel: Vector3::from(row.vel),
        omega: Vector3::from(row.omega),
    };
    model.cross_descending(&s, z, 1e-3, 3.0).unwrap().0.pos
}

#[test]
fn a_drag_the_brain_does_not_know_makes_it_fall_short_by_what_the_physics_says() {
    // Blunt coefficient 0.225 -> 0.25: C_d 0.45 -> 0.50, the top of the
    // range the issue quotes for a ping-pong ball.
    let dir = tempfile::tempdir().unwrap();
    world_with(dir.path(), "common.xml", |t| {
        assert!(t.contains(r#"fluidcoef="0.225 0 1.5 1.0 0""#));
        t.replace(
            r#"fluidcoef="0.225 0 1.5 1.0 0""#,
            r#"fluidcoef="0.25 0 1.5 1.0 0""#,
        )
    });
    let kind = BallKind::Pingpong;
    let (seed, target) = (21, 4);
    let nominal = episode(&common::source_mjcf().join(kind.scene_file()), kind, seed, target);
    let draggy = episode(&dir.path().join("scene_pingpong.xml"), kind, seed, target);
    // The brain planned the same throw: it cannot know the drag. (Not bit
    // for bit: the held ball's drag nudges the arm during the lift, which
    // the encoders see; measured 1.1e-6 relative. A planner that knew the
    // drag would release faster by about a percent.)
    let (v0, v1) = (
        Vector3::from(nominal.release.vel),
        Vector3::from(draggy.release.vel),
    );
    assert!((v0 - v1).norm() < 1e-4 * v0.norm(), "{v0:?} vs {v1:?}");
    // The world's ball falls short by what the drag law gives from the
    // actual release state: integrate it with the nominal and the true drag.
    // Compared 5 cm above the rims, where both balls still fly free (a ball
    // that falls short may touch a rim on its way down).
    let rim_z = knowledge::nominal_rack(kind).unwrap()[target].z + 0.05;
    let dir_xy = Vector3::new(v1.x, v1.y, 0.0).normalize();
    let real = (crossing(&draggy.trajectory, rim_z) - crossing(&nominal.trajectory, rim_z)).dot(&dir_xy);
    let nominal_model = knowledge::flight_model(kind);
    let true_model = FlightModel {
        blunt_drag: 0.25,
        ..nominal_model
    };
    let first = &draggy.trajectory[0];
    let predicted = (predicted_crossing(&true_model, first, rim_z)
        - predicted_crossing(&nominal_model, first, rim_z))
    .dot(&dir_xy);
    assert!(predicted < -0.015, "the extra drag matters: {predicted} m");
    assert!(
        (real - predicted).abs() < 0.003,
        "short by {real:.4} m, the drag law says {predicted:.4} m"
    );
    assert!(nominal.hit, "nominal world: {:.4} m miss", nominal.miss_m);
}

#[test]
fn a_cup_moved_in_the_world_only_is_seen_by_the_camera_and_hit() {
    // Cup 0 (the apex) 10 cm towards the robot in the world's file only (far
    // enough that the ball's path to the told rim clears its far wall).
    let dir = tempfile::tempdir().unwrap();
    world_with(dir.path(), "cups.xml", |t| {
        t.lines()
            .map(|l| {
                if !l.contains("name=\"cup0_") {
                    return l.to_owned();
                }
                let start = l.find("pos=\"").unwrap() + 5;
                let end = start + l[start..].find(' ').unwrap();
                let x: f64 = l[start..end].parse().unwrap();
                format!("{}{:.5}{}", &l[..start], x - 0.10, &l[end..])
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let kind = BallKind::Pingpong;
    let world = Scene::from_path(dir.path().join("scene_pingpong.xml"), kind).unwrap();
    let moved = world.sim.site_pose(world.ids.cups[0].rim).translation.vector;
    let told = knowledge::nominal_rack(kind).unwrap()[0];
    assert!((moved - told - Vector3::new(-0.10, 0.0, 0.0)).norm() < 1e-9);
    let r = episode(&dir.path().join("scene_pingpong.xml"), kind, 22, 0);
    // The robot was told the cup is 10 cm farther; its camera finds it where
    // it is, aims there, and the ball comes down where it aimed. The world
    // scores it. (The aim is the seen rim moved past its centre and, on a
    // first throw, by the mean of the landings over the hand's let-go
    // cycle: 1-2 cm from the centre, against the told cup's 10 cm.)
    let c = crossing(&r.trajectory, told.z);
    let aimed = Vector3::from(r.aimed_m.unwrap());
    assert!((c - aimed).xy().norm() < 0.01, "{c:?} vs aimed {aimed:?}");
    assert!(
        (aimed - moved).xy().norm() < 0.025,
        "aimed {aimed:?} vs moved {moved:?}"
    );
    // The referee's crossing (the free flight's, through a front-rim touch
    // on the way down) from the true rim: the moved one.
    let mut descent = Descent::new(Vector3::new(0.0, 0.0, -9.81));
    for w in r.trajectory.windows(2) {
        descent.note(&w[0].pos.into(), &w[1].pos.into(), moved.z, w[1].t - w[0].t);
    }
    let [x, y] = descent.crossing().unwrap();
    assert!((r.miss_m - (x - moved.x).hypot(y - moved.y)).abs() < 1e-9);
    assert!(
        r.hit && r.landed_cup == Some(0),
        "{:?} {:.4}",
        r.landed_cup,
        r.miss_m
    );
}

#[test]
fn the_brains_nominal_constants_match_the_stock_world() {
    // Not a leak: the stock world is built to the same nominal spec. A drift
    // between the two would be an unintended change to either.
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let world = Scene::load(kind).unwrap().flight_model();
        let brain = knowledge::flight_model(kind);
        assert!((world.mass - brain.mass).abs() < 1e-12, "{kind:?}");
        assert!((world.radius - brain.radius).abs() < 1e-12);
        assert!((world.inertia - brain.inertia).abs() < 1e-3 * brain.inertia);
        assert_eq!(
            (world.blunt_drag, world.angular_drag),
            (brain.blunt_drag, brain.angular_drag)
        );
        assert_eq!((world.density, world.viscosity), (brain.density, brain.viscosity));
        assert_eq!(world.gravity, brain.gravity);
        let world_scene = Scene::load(kind).unwrap();
        let told = knowledge::nominal_rack(kind).unwrap();
        for (k, rim) in told.iter().enumerate() {
            let real = world_scene
                .sim
                .site_pose(world_scene.ids.cups[k].rim)
                .translation
                .vector;
            assert!((real - rim).norm() < 1e-12, "cup {k}");
        }
    }
}

#[test]
fn a_camera_mount_moved_in_the_world_only_is_calibrated_and_the_robot_still_hits() {
    // The overhead camera 8 mm off and turned 0.36 deg in the world's file
    // only: the nominal camera would put the balls 15 mm off, three times
    // what the grasp tolerates. The robot's own calibration finds the mount.
    let dir = tempfile::tempdir().unwrap();
    world_with_moved_camera(dir.path());
    let kind = BallKind::Pingpong;
    let r = episode(&dir.path().join("scene_pingpong.xml"), kind, 23, 2);
    assert!(r.hit, "{:?} {:.4}", r.landed_cup, r.miss_m);
}

/// Every `.rs` file under `dir`, recursively.
fn sources(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out
}

#[test]
fn the_brain_cannot_name_the_world_or_the_harness() {
    // The brain reaches the world only through `io::Body`; the true
    // simulation is a private field of `world::World`. This guards the
    // other half: no brain module names the world's or the harness's
    // types, nor the world's MJCF files (its own are `brain_*.xml`).
    let brain = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/brain");
    let files = sources(&brain);
    assert!(files.len() > 10, "{files:?}");
    let forbidden = [
        "crate::world",
        "crate::harness",
        "crate::cli",
        "World",
        "Watched",
        "scene.xml",
        "scene_pingpong.xml",
        "scene_file",
        // The world's side of the scene assembly (`plant::equipment`).
        "Side::World",
        "cups_file",
        "load_layout",
    ];
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for f in forbidden {
                assert!(
                    !code.contains(f),
                    "{}:{}: the brain names `{f}`: {line}",
                    file.display(),
                    n + 1
                );
            }
        }
    }
}
