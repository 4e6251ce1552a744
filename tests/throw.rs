//! Throws: regression against recorded ball trajectories, physics checks
//! from their release states, and episodes that must hit.

mod common;

use beerpong::brain::Player;
use beerpong::brain::ballistics::BallState;
use beerpong::brain::throw::{ModelPlanner, Planner};
use beerpong::error::Error;
use beerpong::harness::play::{self, TrajectoryRow};
use beerpong::harness::sweep;
use beerpong::plant::{BallKind, Scene};
use beerpong::world::World;
use beerpong::world::uncertainty::WorldSpec;
use nalgebra::Vector3;
use std::path::PathBuf;

fn stock_world(ball: BallKind) -> World {
    World::load(ball, WorldSpec::Nominal)
        .unwrap()
        .with_camera()
        .unwrap()
}

/// (file, ball, seed, target) as `make record` writes them.
const RECORDED: [(&str, BallKind, u64, usize); 6] = [
    ("seed_s101_cup0.csv", BallKind::Seed, 101, 0),
    ("seed_s102_cup3.csv", BallKind::Seed, 102, 3),
    ("seed_s103_cup5.csv", BallKind::Seed, 103, 5),
    ("pingpong_s104_cup0.csv", BallKind::Pingpong, 104, 0),
    ("pingpong_s105_cup1.csv", BallKind::Pingpong, 105, 1),
    ("pingpong_s106_cup2.csv", BallKind::Pingpong, 106, 2),
];

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

#[test]
fn episodes_reproduce_their_recorded_ball_trajectories() {
    let handles: Vec<_> = [BallKind::Seed, BallKind::Pingpong]
        .into_iter()
        .map(|kind| {
            std::thread::spawn(move || {
                let mut world = stock_world(kind);
                for (file, ball, seed, target) in RECORDED.iter().filter(|r| r.1 == kind) {
                    let recorded = play::read_trajectory_csv(&data(file)).unwrap();
                    let r = play::episode(&mut world, Planner::Model, *seed, *target).unwrap();
                    assert!(r.hit, "{file}: the recorded episode hit");
                    assert_eq!(
                        r.trajectory.len(),
                        recorded.len(),
                        "{file}: {ball:?} trajectory length"
                    );
                    let worst = r
                        .trajectory
                        .iter()
                        .zip(&recorded)
                        .map(|(a, b)| (Vector3::from(a.pos) - Vector3::from(b.pos)).norm())
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= 1e-6,
                        "{file}: ball position differs by {worst:e} m from the recording"
                    );
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn recorded_free_flights_agree_with_an_independent_integration() {
    for (file, kind, _, _) in RECORDED {
        let rows: Vec<TrajectoryRow> = play::read_trajectory_csv(&data(file)).unwrap();
        let model = Scene::load(kind).unwrap().flight_model();
        let r = kind.radius();
        let first = rows[0];
        let mut s = BallState {
            pos: first.pos.into(),
            vel: first.vel.into(),
            omega: first.omega.into(),
        };
        // Until the ball comes down near the cups' rims (0.11 m), nothing
        // but air touches it.
        let mut compared = 0;
        let mut worst: f64 = 0.0;
        for w in rows.windows(2) {
            s = model.step(&s, w[1].t - w[0].t);
            let p = Vector3::from(w[1].pos);
            if p.z < 0.11 + r + 0.01 && w[1].vel[2] < 0.0 {
                break;
            }
            worst = worst.max((p - s.pos).norm());
            compared += 1;
        }
        assert!(compared > 200, "{file}: only {compared} steps of free flight");
        // Measured: 1.7e-9 to 2.0e-9 m (seed ball), 2.2e-8 to 2.4e-8 m
        // (ping-pong) over 539-575 steps; 1e-6 m leaves a factor 40, while
        // 0.1 % more blunt drag in the flight model shows as 1.2e-5 m (seed
        // ball) and 1.8e-4 m (ping-pong).
        assert!(worst < 1e-6, "{file}: independent integration off by {worst:e} m");
    }
}

#[test]
fn dozens_of_episodes_per_ball_all_hit() {
    // Every cup, both balls.
    let handles: Vec<_> = [
        (BallKind::Seed, vec![0, 1, 2, 3, 4, 5]),
        (BallKind::Pingpong, vec![0, 1, 2, 3, 4, 5]),
    ]
    .into_iter()
    .map(|(kind, cups)| {
        std::thread::spawn(move || {
            let mut world = stock_world(kind);
            let mut n = 0;
            for k in 0..24 {
                let (seed, _) = sweep::episode_seed(7000, k, 6);
                let target = cups[k % cups.len()];
                let r = play::episode(&mut world, Planner::Model, seed, target).unwrap();
                assert!(
                    r.hit,
                    "{kind:?} seed {seed} cup {target}: missed by {:.1} mm (landed {:?})",
                    r.miss_m * 1e3,
                    r.landed_cup
                );
                assert!(
                    r.peak_joint_speed_frac.iter().all(|f| *f <= 1.0),
                    "{kind:?} seed {seed}: {:?}",
                    r.peak_joint_speed_frac
                );
                n += 1;
            }
            n
        })
    })
    .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), 24);
    }
}

#[test]
fn an_unreachable_cup_is_refused_with_the_numbers() {
    let mut world = stock_world(BallKind::Pingpong);
    // A robot allowed only 60 % of its joint speeds cannot reach the back row.
    let mut brain = Player::new(BallKind::Pingpong, ModelPlanner::new(BallKind::Pingpong).unwrap()).unwrap();
    brain.throw.speed_fraction = 0.6;
    let err = match play::play(&mut world, &mut brain, Planner::Model, 5, 4, None) {
        Ok(r) => panic!("reached cup 4 at 60 % speed: hit {}", r.hit),
        Err(e) => e,
    };
    match &err {
        Error::OutOfReach {
            cup,
            needed,
            available,
            speed_fraction,
            short,
        } => {
            assert_eq!((*cup, *speed_fraction), (4, 0.6));
            assert!(needed > available && *available > 1.0, "{err}");
            assert!(short.is_some_and(|s| s > 0.0), "{err}");
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("m/s"), "{err}");
    let err = play::episode(&mut world, Planner::Model, 5, 9).unwrap_err();
    assert!(matches!(err, Error::UnknownCup { cup: 9, count: 6 }), "{err:?}");
}

#[test]
fn shards_are_disjoint_and_cover_the_sweep() {
    let mut all: Vec<usize> = (1..=4)
        .flat_map(|i| sweep::shard_indices(30, (i, 4)).unwrap())
        .collect();
    all.sort();
    assert_eq!(all, (0..30).collect::<Vec<_>>());
    assert!(sweep::shard_indices(30, (0, 4)).is_err());
    assert!(sweep::shard_indices(30, (5, 4)).is_err());
    // Every cup targeted equally.
    let targets: Vec<usize> = (0..600).map(|k| sweep::episode_seed(1, k, 6).1).collect();
    for c in 0..6 {
        assert_eq!(targets.iter().filter(|t| **t == c).count(), 100);
    }
}

/// A sweep plays its episodes with one world and one brain per thread: an
/// episode must come out as it does for a fresh brain, whichever episode
/// came before (the planner once carried its last aims into the next run,
/// and a sweep's game then differed from the same seed's standalone game).
#[test]
fn a_brain_that_played_before_plays_an_episode_as_a_fresh_one_does() {
    let (first, second) = (16294208416658607535u64, 7960286522194355700u64);
    let run = |brain: &mut Player<ModelPlanner>, seed: u64, target: usize| {
        let mut world = stock_world(BallKind::Seed);
        play::play(&mut world, brain, Planner::Model, seed, target, None).unwrap()
    };
    let fresh = || Player::new(BallKind::Seed, ModelPlanner::new(BallKind::Seed).unwrap()).unwrap();
    let alone = run(&mut fresh(), second, 1);
    let mut brain = fresh();
    run(&mut brain, first, 0);
    let after = run(&mut brain, second, 1);
    common::assert_same_miss(&alone, &after);
    common::assert_same_flight(&alone, &after);
}
