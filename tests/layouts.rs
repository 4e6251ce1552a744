//! Tables and racks (`--table`, `--rack`): the world builds each from the
//! rules (`layout`), the robot is told the nominal rack (or, for a random
//! one, nothing) and finds the cups with its camera.

use beerpong::brain::throw::Planner;
use beerpong::harness::play;
use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::BallKind;
use beerpong::world::World;
use beerpong::world::placement::{self, PlacementConfig};
use beerpong::world::uncertainty::WorldSpec;
use beerpong::{Error, plant::Scene};

fn world(ball: BallKind, layout: Layout) -> World {
    World::load_layout(ball, layout, WorldSpec::Nominal)
        .unwrap()
        .with_camera()
        .unwrap()
}

#[test]
fn the_back_cup_of_the_ten_rack_is_hit() {
    let layout = Layout::new(Table::Seed, Rack::Ten);
    let mut w = world(BallKind::Seed, layout);
    let r = play::episode(&mut w, Planner::Model, 3, 9).unwrap();
    assert_eq!(r.landed_cup, Some(9), "{}", r.to_text());
}

#[test]
fn a_random_rack_the_robot_was_not_told_about_is_found_and_hit() {
    let layout = Layout::new(Table::Seed, Rack::Random);
    let mut w = world(BallKind::Seed, layout);
    for (seed, cup) in [(5, 3), (6, 0)] {
        let r = play::episode(&mut w, Planner::Model, seed, cup).unwrap();
        let spots = placement::random_rack(seed, layout).unwrap();
        let rim = w
            .truth()
            .sim
            .site_pose(w.truth().ids.cups[cup].rim)
            .translation
            .vector;
        // The world's cup is where the random rack put it, far from its
        // six-rack spot, and the ball is in it.
        assert!((rim.xy() - nalgebra::Vector2::from(spots[cup])).norm() < 1e-9);
        assert_eq!(r.landed_cup, Some(cup), "seed {seed}: {}", r.to_text());
    }
}

#[test]
fn random_racks_are_seeded_apart_on_the_far_half_and_numbered_from_the_front() {
    let layout = Layout::new(Table::Regulation, Rack::Random);
    let (x, y_max, gap) = layout.random_area();
    for seed in 0..200 {
        let cups = placement::random_rack(seed, layout).unwrap();
        assert_eq!(cups, placement::random_rack(seed, layout).unwrap());
        assert_eq!(cups.len(), layout.cup_count());
        for (i, a) in cups.iter().enumerate() {
            assert!(a[0] >= x[0] && a[0] <= x[1] && a[1].abs() <= y_max, "{a:?}");
            for b in &cups[i + 1..] {
                assert!((a[0] - b[0]).hypot(a[1] - b[1]) >= gap);
                assert!(a[0] <= b[0]);
            }
        }
    }
    assert_ne!(
        placement::random_rack(0, layout).unwrap(),
        placement::random_rack(1, layout).unwrap()
    );
}

#[test]
fn balls_stay_on_the_narrow_regulation_table() {
    let mut scene =
        Scene::load_layout(BallKind::Pingpong, Layout::new(Table::Regulation, Rack::Six)).unwrap();
    let half = 0.5 * Table::Regulation.spec().width;
    for seed in 0..100 {
        let balls = placement::set_up(&mut scene, seed, &PlacementConfig::default()).unwrap();
        for b in balls {
            assert!(b.y.abs() <= half - 0.03 + 1e-12, "seed {seed}: {b}");
        }
    }
}

/// The regulation rack lies 2.0–2.3 m from the robot's base: past what the
/// swing of joints 2–4 can throw. The swing over every joint throws the
/// seed ball to its apex and its back corner (the base and wrist 2 swing
/// too, every joint within its limit); the ping-pong ball, slowed more by
/// the air, stays out of reach even of it, and the robot says so with the
/// numbers instead of throwing short.
#[test]
fn the_six_joint_swing_reaches_the_regulation_rack_with_the_seed_ball_not_the_pingpong_ball() {
    let mut w = world(BallKind::Seed, Layout::new(Table::Regulation, Rack::Ten));
    for cup in [0, 9] {
        let r = play::episode(&mut w, Planner::Model, 3, cup).unwrap();
        assert_eq!(r.landed_cup, Some(cup), "{}", r.to_text());
        let peak = r.peak_joint_speed_frac;
        assert!(peak[0] > 0.5 && peak[4] > 0.5, "{peak:?}");
        assert!(peak.iter().all(|&p| p <= 1.0), "{peak:?}");
        assert_planned_flight_is_free(&r.planned_path, r.planned_spin.expect("a rollout's spin"));
    }
    let mut w = world(BallKind::Pingpong, Layout::new(Table::Regulation, Rack::Ten));
    let err = play::episode(&mut w, Planner::Model, 3, 0).unwrap_err();
    match &err {
        Error::OutOfReach {
            cup,
            needed,
            available,
            ..
        } => {
            assert_eq!(*cup, 0);
            assert!(needed > available && *available > 4.4, "{err}");
        }
        other => panic!("{other:?}"),
    }
}

/// The planned flight starts where the ball flies free: the flight model
/// from its first points (1 ms apart) follows it to the floor. (The
/// six-joint swing's opening fingers push the ball for some 40 ms after
/// the weld lets go; from the let-go, the model is off by decimetres.)
fn assert_planned_flight_is_free(path: &[nalgebra::Vector3<f64>], spin: nalgebra::Vector3<f64>) {
    use beerpong::brain::ballistics::BallState;
    let flight = beerpong::brain::knowledge::flight_model(BallKind::Seed);
    let mut s = BallState {
        pos: path[0],
        vel: (4.0 * path[1] - 3.0 * path[0] - path[2]) / 2e-3,
        omega: spin,
    };
    let mut worst: f64 = 0.0;
    for p in &path[1..] {
        s = flight.step(&s, 1e-3);
        worst = worst.max((s.pos - p).norm());
    }
    assert!(path.len() > 300, "{} points", path.len());
    // Measured: 0.5 mm for cup 0, 0.1 mm for cup 9 (the spin included:
    // 6.8 mm without it).
    assert!(worst < 2e-3, "the planned flight leaves free flight by {worst} m");
}
