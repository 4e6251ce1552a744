//! Whole games (`beerpong game`): the robot clears the rack, sees where
//! each ball went, and learns from its misses what the world did not tell
//! it. The world takes hit cups away and returns the balls.

use beerpong::brain::player;
use beerpong::brain::throw::Planner;
use beerpong::harness::game::{self, GameReport};
use beerpong::layout::{Layout, Rack, Table, formation};
use beerpong::plant::{BallKind, Scene};
use beerpong::world::World;
use beerpong::world::rerack::Reracks;
use beerpong::world::uncertainty::WorldSpec;

mod common;

fn play_game(scene: Scene, seed: u64, max_throws: usize) -> GameReport {
    play_game_reracked(scene, seed, max_throws, &Reracks::default())
}

fn play_game_reracked(scene: Scene, seed: u64, max_throws: usize, reracks: &Reracks) -> GameReport {
    let ball = scene.ball_kind;
    let mut world = World::new(scene).with_camera().unwrap();
    // The brain loads its own files from the stock MJCF directory.
    let mut brain = player(ball, Layout::default(), Planner::Model).unwrap();
    let r = game::game(
        &mut world,
        brain.as_mut(),
        Planner::Model,
        seed,
        max_throws,
        reracks,
        None,
    )
    .unwrap();
    eprintln!("{}", r.to_text());
    r
}

#[test]
fn a_nominal_game_is_cleared_and_the_robot_sees_where_each_ball_went() {
    let r = play_game(Scene::load(BallKind::Seed).unwrap(), 1, 10);
    assert!(r.cleared, "{}", r.to_text());
    assert_eq!((r.cups_left, r.throws_to_clear), (0, Some(r.throws)));
    assert_eq!(r.hits, 6);
    for t in &r.throw_log {
        let (seen, truth) = (t.observed_landing.unwrap(), t.landing.unwrap());
        let error = (seen[0] - truth[0]).hypot(seen[1] - truth[1]);
        assert!(error < 0.005, "seen {seen:?}, truly {truth:?}");
        // The target's rim, as the world had it (nominal: at its spot), is
        // what the miss is measured from.
        let (rim, spot) = (t.target_rim.unwrap(), Layout::default().spots()[t.target]);
        assert!(
            (rim[0] - spot[0]).hypot(rim[1] - spot[1]) < 1e-3,
            "{rim:?} {spot:?}"
        );
        let miss = (truth[0] - rim[0]).hypot(truth[1] - rim[1]);
        assert!((miss - t.miss_m.unwrap()).abs() < 1e-12);
        // Its hand lets go on time, and the flights say so.
        let late = t.observed_fit.unwrap().let_go_late_s.unwrap();
        assert!(late.abs() < 0.0015, "read {late} s late");
    }
    // Each ball comes down past its rim's centre, in the middle of the
    // crossings that go in (`brain::capture`): for the seed ball, which
    // keeps no bounce, coming down at 40-60 degrees, r cot(theta) / 2 =
    // 7.2-14.9 mm along the throw.
    let along: Vec<f64> = r
        .throw_log
        .iter()
        .map(|t| {
            let (truth, rim) = (t.landing.unwrap(), t.target_rim.unwrap());
            let d = rim[0].hypot(rim[1]);
            ((truth[0] - rim[0]) * rim[0] + (truth[1] - rim[1]) * rim[1]) / d
        })
        .collect();
    let mean = along.iter().sum::<f64>() / along.len() as f64;
    assert!((0.007..0.015).contains(&mean), "{along:?}");
    // Every cup hit once: no throw went at a cup already taken.
    let mut targets: Vec<usize> = r
        .throw_log
        .iter()
        .filter(|t| t.landed_cup.is_some())
        .map(|t| t.target)
        .collect();
    targets.sort();
    assert_eq!(targets, (0..6).collect::<Vec<_>>());
}

/// Re-racked at 3 cups left, untold: the robot sees the rack change, names
/// the new triangle from its side, and clears it without a throw at a spot
/// where no cup stands.
#[test]
fn a_re_rack_the_robot_was_not_told_of_is_seen_renamed_and_cleared() {
    let reracks = Reracks::new(&[3], 6).unwrap();
    let r = play_game_reracked(Scene::load(BallKind::Seed).unwrap(), 1, 10, &reracks);
    assert!(r.cleared, "{}", r.to_text());
    // The re-rack came once three cups were left, after the ball that hit
    // the third settled.
    let [rerack] = &r.reracks[..] else {
        panic!("one re-rack: {:?}", r.reracks)
    };
    let hits_before = r.throw_log[..rerack.after_throw]
        .iter()
        .filter(|t| t.landed_cup.is_some());
    assert_eq!(hits_before.count(), 3);
    assert!(r.throw_log[rerack.after_throw - 1].landed_cup.is_some());
    assert_eq!((rerack.cups, rerack.moved.len()), (3, 3));
    // The world's cups after it: a 2-1 triangle, rims touching (80 mm),
    // apex towards the robot on the axis, the back row's rims 25 mm from
    // the table's far end (1.73 m).
    let p = &rerack.rims;
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        assert!((dist(p[a], p[b]) - 0.08).abs() < 1e-5, "{p:?}");
    }
    assert!(p[0][1].abs() < 1e-9 && p[0][0] < p[1][0], "{p:?}");
    for back in &p[1..] {
        assert!((back[0] + 0.04 - (1.73 - 0.025)).abs() < 1e-6, "{p:?}");
    }
    // The robot saw it before its next throw and named the three afresh.
    let [seen] = &r.reracks_seen[..] else {
        panic!("one re-rack seen: {:?}", r.reracks_seen)
    };
    assert_eq!((seen.after_throws, seen.rims.len()), (rerack.after_throw, 3));
    for t in &r.throw_log[rerack.after_throw..] {
        assert!(t.target < 3, "named 0..2 after the re-rack: {}", r.to_text());
    }
    // Every throw aimed where a cup stood.
    for t in &r.throw_log {
        let e = t.belief_error_m.unwrap();
        assert!(
            e < 0.005,
            "believed rim {e} m off cup {:?}: {}",
            t.target_cup,
            r.to_text()
        );
    }
}

/// A re-rack moves only the cups left, each within the world's cup jitter
/// of its spot, the same for the same seed and index.
#[test]
fn a_re_rack_moves_the_cups_left_into_the_formation_with_the_worlds_jitter() {
    let spec = WorldSpec::parse("realistic").unwrap();
    let rerack = |index: u64| {
        let mut world = World::load(BallKind::Seed, spec.clone()).unwrap();
        world.set_up(7).unwrap();
        for k in [0, 2, 4] {
            world.take_away_cup(k).unwrap();
        }
        let rims = world.rerack(7, index).unwrap().unwrap();
        assert_eq!(world.cups_left(), [1, 3, 5], "taken cups stay away");
        let s = world.truth();
        for (&k, rim) in [1, 3, 5].iter().zip(&rims) {
            let p = s.sim.site_pose(s.ids.cups[k].rim).translation.vector;
            assert!((p.x - rim[0]).abs() < 1e-12 && (p.y - rim[1]).abs() < 1e-12);
            let base = s.sim.site_pose(s.ids.cups[k].base).translation.vector;
            assert!(
                (base.xy() - p.xy()).norm() < 1e-12 && base.z.abs() < 1e-9,
                "cup {k} stands"
            );
        }
        rims
    };
    let spots = formation(Table::Seed, 3).unwrap();
    let rims = rerack(0);
    for (rim, spot) in rims.iter().zip(&spots) {
        let d = (rim[0] - spot[0]).hypot(rim[1] - spot[1]);
        assert!(d <= 0.005 + 1e-12, "{d}: within realistic.toml's cup_jitter_m");
    }
    assert_eq!(rerack(0), rims);
    assert_ne!(rerack(1), rims);
}

/// The ball's drag raised in the world's files only (blunt coefficient
/// 0.225 → 0.265, C_d 0.53): the first throw falls short and misses; the
/// robot sees where it came down and aims the next ones long by what it
/// saw, and they go in. (At that drag the back row is beyond the UR3's
/// limits once the robot knows it: it says so and stops.)
#[test]
fn the_robot_learns_a_drag_it_was_not_told_from_where_its_balls_came_down() {
    let dir = tempfile::tempdir().unwrap();
    common::world_with(dir.path(), "common.xml", |t| {
        assert!(t.contains(r#"fluidcoef="0.225 0 1.5 1.0 0""#));
        t.replace(
            r#"fluidcoef="0.225 0 1.5 1.0 0""#,
            r#"fluidcoef="0.265 0 1.5 1.0 0""#,
        )
    });
    let scene = Scene::from_path(dir.path().join("scene_pingpong.xml"), BallKind::Pingpong).unwrap();
    let r = play_game(scene, 2, 6);
    for t in &r.throw_log {
        eprintln!("seen {:?} truly {:?}", t.observed_landing, t.landing);
    }
    let landed: Vec<Option<usize>> = r.throw_log.iter().map(|t| t.landed_cup).collect();
    assert_eq!(landed[0], None, "the first throw should miss: {}", r.to_text());
    assert!(landed[1].is_some() && landed[2].is_some(), "{}", r.to_text());
    let first = r.throw_log[0].observed_landing.unwrap();
    let rim = r.throw_log[0].target;
    assert!(first[0] < 1.56, "seen short of cup {rim}: {first:?}");
}

/// A hand that lets go 6 ms late (a world-only change: the robot still
/// believes its gripper's nominal latency) throws 2 % slow on the first
/// throw; the watched flight tells by how much, and from then on the
/// fingers open that much earlier.
#[test]
fn the_robot_learns_how_late_its_hand_lets_go_from_the_flights_it_watches() {
    learns_a_late_hand(BallKind::Seed);
}

/// The same with the ping-pong ball, whose drag (3 m/s² at 5 m/s) the
/// twin once took for a push to the end of its flight: no flight was read
/// at all then.
#[test]
fn the_robot_learns_how_late_its_hand_lets_go_from_the_ping_pong_balls_it_watches() {
    learns_a_late_hand(BallKind::Pingpong);
}

fn learns_a_late_hand(ball: BallKind) {
    let mut scene = Scene::load(ball).unwrap();
    scene.gripper.release_jitter = 0.006;
    let r = play_game(scene, 1, 3);
    let late: Vec<f64> = r
        .throw_log
        .iter()
        .map(|t| t.observed_fit.unwrap().let_go_late_s.unwrap())
        .collect();
    for l in &late {
        assert!(
            (l - 0.006).abs() < 0.0015,
            "read {late:?} s late against 0.006: {}",
            r.to_text()
        );
    }
    let hits = r.throw_log[1..].iter().filter(|t| t.landed_cup.is_some()).count();
    assert_eq!(hits, 2, "{}", r.to_text());
}

#[test]
fn cli_game_prints_the_report_as_json() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(["game", "--seed", "1", "--max-throws", "2", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "seed",
        "rack",
        "table",
        "ball",
        "world",
        "throws",
        "hits",
        "cleared",
        "cups_left",
        "throws_to_clear",
        "throw_log",
        "sim_time_s",
        "wall_time_s",
    ] {
        assert!(j.get(key).is_some(), "{key} missing: {j}");
    }
    assert_eq!(
        (j["rack"].as_str(), j["table"].as_str()),
        (Some("six"), Some("seed"))
    );
    assert_eq!(j["throws"], 2);
    assert_eq!(j["cleared"], false);
    assert_eq!(j["cups_left"], 6 - j["hits"].as_u64().unwrap());
    assert!(j["throws_to_clear"].is_null());
    let log = j["throw_log"].as_array().unwrap();
    assert_eq!(log.len(), 2);
    for t in log {
        for key in [
            "target",
            "landed_cup",
            "miss_m",
            "observed_landing",
            "landing",
            "target_rim",
        ] {
            assert!(t.get(key).is_some(), "{key} missing: {t}");
        }
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(["game", "--max-throws", "0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

/// A game whose first throws are called (`game --call`).
fn called_game(seed: u64, max_throws: usize, calls: &[&str]) -> beerpong::Result<GameReport> {
    let mut world = World::new(Scene::load(BallKind::Seed).unwrap())
        .with_camera()
        .unwrap();
    let mut brain = player(BallKind::Seed, Layout::default(), Planner::Model).unwrap();
    let calls: Vec<String> = calls.iter().map(|c| c.to_string()).collect();
    let rules = game::GameRules {
        max_throws,
        reracks: &Reracks::default(),
        calls: &calls,
    };
    game::called_game(&mut world, brain.as_mut(), Planner::Model, seed, rules, None)
}

#[test]
fn a_called_cup_is_thrown_at_and_calling_it_again_once_gone_is_an_error() {
    let once = called_game(2, 1, &["hit the back left cup"]).unwrap();
    // The back left: cup 5, at +y (the shooter's left).
    assert_eq!(once.throw_log[0].target, 5, "{}", once.to_text());
    let hit = once.throw_log[0].landed_cup == Some(5);
    // The same game, the cup called twice: once hit, it is gone.
    match called_game(2, 2, &["back left", "cup 5"]) {
        Err(beerpong::Error::CupGone { cup: 5, name }) => {
            assert!(hit, "gone though the first throw missed it");
            assert_eq!(name.as_deref(), Some("back left"));
        }
        Ok(r) => {
            assert!(!hit, "cup 5 was hit, yet called again: {}", r.to_text());
            assert!(r.throw_log.iter().all(|t| t.target == 5), "{}", r.to_text());
        }
        Err(e) => panic!("{e}"),
    }
}

/// A thrown ball that comes back off a rim may still roll on the robot's
/// side when the robot looks, and the ball boy puts it back elsewhere once
/// it lies still (at a0bbba2, game 76 of the ping-pong row swung an empty
/// hand so). In this game (ping-pong, realistic world, the row's game 19
/// seed; game 76's until the camera's images changed in session 32, which
/// moved its first throw) the first throw bounces back: the robot sees the
/// balls move between two looks and looks again, and every throw throws a
/// ball. (`sweep --games 120 --max-throws 2 --ball pingpong --table seed
/// --rack ten --world realistic` finds two such games: 19 and 115.)
#[test]
fn a_ball_still_rolling_is_waited_for_and_every_throw_throws_a_ball() {
    let layout = Layout::new(Table::Seed, Rack::Ten);
    let spec = WorldSpec::parse("realistic").unwrap();
    let mut world = World::load_layout(BallKind::Pingpong, layout, spec)
        .unwrap()
        .with_camera()
        .unwrap();
    let mut brain = player(BallKind::Pingpong, layout, Planner::Model).unwrap();
    let seed = 15571913878924461484;
    let r = game::game(
        &mut world,
        brain.as_mut(),
        Planner::Model,
        seed,
        2,
        &Reracks::default(),
        None,
    )
    .unwrap();
    eprintln!("{}", r.to_text());
    assert!(
        r.throw_log.iter().all(|t| t.landing.is_some()),
        "a throw threw nothing"
    );
    // The usual wait after the park (what is left of the ball boy's), and
    // a look again at least once; to within a tick's rounding.
    use beerpong::brain::timeline::Phase;
    let parts = &r.throw_log[1].since_last_release_s.as_ref().unwrap().parts;
    let (wait, park) = (parts[&Phase::Wait], parts[&Phase::Park]);
    let usual = beerpong::brain::BALL_BOY_WAIT - park;
    assert!(
        wait >= usual + beerpong::brain::STILL_GAP - 1e-3,
        "waited {wait} s after a park of {park} s"
    );
}
