//! The robot's sensors and actuators as the world runs them: encoder noise,
//! command latency and image noise drawn per episode act on what the brain
//! gets, and the brain measures the latency it is not told.

use beerpong::brain::knowledge::Knowledge;
use beerpong::brain::latency;
use beerpong::brain::runner::Runner;
use beerpong::brain::twin::Twin;
use beerpong::io::{Body, Command};
use beerpong::plant::BallKind;
use beerpong::world::World;
use beerpong::world::uncertainty::WorldSpec;
use std::path::Path;

/// A world file that draws only `key` (`tests/data/stock.toml`, every
/// other range at its stock value).
fn only(dir: &Path, key: &str, value: &str) -> WorldSpec {
    drawing(dir, &[(key, value)])
}

/// A world file that draws only the `(key, value)` lines given, every other
/// range at its stock value.
fn drawing(dir: &Path, lines: &[(&str, &str)]) -> WorldSpec {
    let stock =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/stock.toml")).unwrap();
    let mut found = vec![false; lines.len()];
    let text: String = stock
        .lines()
        .map(|l| {
            for (k, (key, value)) in lines.iter().enumerate() {
                if l.starts_with(&format!("{key} =")) {
                    found[k] = true;
                    return format!("{key} = {value}");
                }
            }
            l.to_owned()
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(found.iter().all(|f| *f), "{lines:?} not all in stock.toml");
    let path = dir.join(format!("{}.toml", lines[0].0));
    std::fs::write(&path, text).unwrap();
    WorldSpec::parse(path.to_str().unwrap()).unwrap()
}

#[test]
fn the_robot_measures_a_latency_it_was_not_told() {
    let dir = tempfile::tempdir().unwrap();
    let kind = BallKind::Pingpong;
    let knowledge = Knowledge::load(kind).unwrap();
    let mut twin = Twin::load(kind).unwrap();
    for ms in [0, 2, 5, 8] {
        let s = ms as f64 / 1e3;
        let spec = only(dir.path(), "command_latency_s", &format!("[{s}, {s}]"));
        let mut world = World::load(kind, spec).unwrap();
        world.set_up(3).unwrap();
        let mut runner = Runner::new(&mut world, knowledge.limits);
        runner.wait(0.1).unwrap();
        let measured = latency::measure(&mut runner, &mut twin).unwrap();
        assert_eq!(measured, ms, "{ms} ms");
    }
}

#[test]
fn commands_act_a_latency_late() {
    let dir = tempfile::tempdir().unwrap();
    let spec = only(dir.path(), "command_latency_s", "[0.006, 0.006]");
    let mut world = World::load(BallKind::Seed, spec).unwrap();
    world.set_up(1).unwrap();
    let mut step = Command::hold([-0.4; 3]);
    step.arm_velocity[5] = 1.0;
    // The true wrist speed stays at rest for the 6 ticks the command waits.
    let moving: Vec<bool> = (0..10)
        .map(|_| {
            world.send(&step).unwrap();
            world.truth().joints().qd[5].abs() > 1e-3
        })
        .collect();
    assert_eq!(&moving[..6], &[false; 6], "{moving:?}");
    assert!(moving[6..].iter().all(|m| *m), "{moving:?}");
}

#[test]
fn encoders_read_the_joints_with_their_drawn_noise() {
    let mut world = World::load(BallKind::Seed, WorldSpec::parse("realistic").unwrap()).unwrap();
    world.set_up(4).unwrap();
    let sigma = world.drawn().unwrap().encoder;
    let hold = Command::hold([-0.4; 3]);
    let (mut sum, mut sum2, n) = (0.0, 0.0, 2000);
    for _ in 0..n {
        world.send(&hold).unwrap();
        let e = world.observe().q[1] - world.truth().joints().q[1];
        sum += e;
        sum2 += e * e;
    }
    let (mean, sd) = (
        sum / n as f64,
        (sum2 / n as f64 - (sum / n as f64).powi(2)).sqrt(),
    );
    // 2000 samples: the standard deviation to about 3 %, the mean to 2 % of σ.
    assert!(
        (sd / sigma.joint_angle_sigma_rad - 1.0).abs() < 0.1,
        "{sd} vs {sigma:?}"
    );
    assert!(mean.abs() < 0.1 * sigma.joint_angle_sigma_rad, "{mean}");
    // A nominal world reads exactly.
    let mut nominal = World::load(BallKind::Seed, WorldSpec::Nominal).unwrap();
    nominal.set_up(4).unwrap();
    nominal.send(&hold).unwrap();
    assert_eq!(nominal.observe().q, nominal.truth().joints().q);
}

/// Closing on nothing (the arm up, the hand empty), with the largest drawn
/// latency and the encoders' noise, from open and from where the pick's
/// settle leaves the fingers: every finger ramps all the way to its stop;
/// none is taken for stalled on a ball merely because it answers its
/// set-points a latency late.
#[test]
fn fingers_closing_on_nothing_are_not_taken_for_stalled() {
    use beerpong::brain::pick::{PickConfig, close_until_contact};
    use beerpong::brain::runner::FINGERS_OPEN;
    use beerpong::plant::gripper::{finger_angle_with_gap, finger_contact_angle};
    let dir = tempfile::tempdir().unwrap();
    let spec = drawing(
        dir.path(),
        &[
            ("command_latency_s", "[0.008, 0.008]"),
            ("finger_angle_sigma_rad", "2e-3"),
        ],
    );
    let kind = BallKind::Pingpong;
    let knowledge = Knowledge::load(kind).unwrap();
    let mut twin = Twin::load(kind).unwrap();
    let cfg = PickConfig::default();
    let stop = finger_contact_angle(kind.radius()) - cfg.finger_clearance;
    let mut world = World::load(kind, spec).unwrap();
    let ready = finger_angle_with_gap(kind.radius(), cfg.ready_finger_gap);
    for seed in 0..6 {
        world.set_up(seed).unwrap();
        let mut runner = Runner::new(&mut world, knowledge.limits);
        runner.wait(0.1).unwrap();
        runner.latency_ticks = latency::measure(&mut runner, &mut twin).unwrap();
        runner.fingers = if seed % 2 == 0 { FINGERS_OPEN } else { [ready; 3] };
        runner.wait(0.5).unwrap();
        close_until_contact(&mut runner, kind.radius(), &cfg).unwrap();
        for (i, f) in runner.fingers.iter().enumerate() {
            eprintln!("seed {seed} finger {i}: set-point {f:.4}, stop {stop:.4}");
            assert!(
                *f >= stop - 1e-9,
                "seed {seed}: finger {i} stopped at {f:.4} rad short of {stop:.4}"
            );
        }
    }
}
