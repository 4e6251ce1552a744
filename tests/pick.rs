//! Control within the UR3's limits and picking balls up.

mod common;
use beerpong::brain::control::Trajectory;
use beerpong::brain::limits::Limits;
use beerpong::brain::pick::{self, PickConfig};
use beerpong::brain::throw::Planner;
use beerpong::error::Error;
use beerpong::harness::pick::{PickReport, run_pick};
use beerpong::plant::{BallKind, Scene};
use beerpong::world::World;
use beerpong::world::placement::{self, PlacementConfig};
use beerpong::world::uncertainty::WorldSpec;
use nalgebra::Vector3;
use proptest::prelude::*;

/// Every arm joint's range in mjcf/robot.xml: +-360 deg (UR3 datasheet),
/// written with four decimals.
#[allow(clippy::approx_constant)]
const JOINT_RANGE: f64 = 6.2832;

fn limits() -> Limits {
    let scene = Scene::load(BallKind::Seed).unwrap();
    Limits::from_model(scene.sim.model(), &scene.ids).unwrap()
}

#[test]
fn limits_come_from_the_model() {
    let scene = Scene::load(BallKind::Seed).unwrap();
    let l = Limits::from_model(scene.sim.model(), &scene.ids).unwrap();
    let pi = std::f64::consts::PI;
    // UR3 datasheet: torques 56, 56, 28, 12, 12, 12 N m; speeds 180 deg/s
    // for base, shoulder and elbow, 360 deg/s for the wrists; +-360 deg on
    // every joint (mjcf/actuators.xml, mjcf/robot.xml).
    assert_eq!(l.torque, [56.0, 56.0, 28.0, 12.0, 12.0, 12.0]);
    for i in 0..6 {
        let expected = if i < 3 { pi } else { 2.0 * pi };
        assert!((l.speed[i] - expected).abs() < 1e-4);
        assert_eq!(l.position[i], (-JOINT_RANGE, JOINT_RANGE), "joint {i} range");
        assert!((l.position[i].1 - 2.0 * pi).abs() < 1e-4);
    }
    // Acceleration: the model's <numeric name="ur3_accel_limit">, joint by
    // joint; UR's controller defaults, 15 rad/s^2 for the big joints and 25
    // for the wrists (README, "Reaching and grasping").
    let numeric = scene.sim.model().numeric("ur3_accel_limit").unwrap();
    assert_eq!(numeric.len(), 6);
    for (i, (got, want)) in l.accel.iter().zip(numeric).enumerate() {
        assert_eq!(got.to_bits(), want.to_bits(), "joint {i}");
    }
    assert_eq!(l.accel, [15.0, 15.0, 15.0, 25.0, 25.0, 25.0]);
}

/// `l` with the speed and acceleration limits scaled by `frac`.
fn scaled(l: &Limits, frac: f64) -> Limits {
    l.scaled(frac)
}

/// Samples `t` densely (4000 intervals) and checks what a rest-to-rest move
/// within `frac` of the limits must do, from the samples alone: it starts at
/// rest at `start` and ends at rest at `goal`; every sample lies in
/// the joint ranges; velocities and accelerations stay within the scaled
/// limits, and so do the finite differences of positions and velocities (so
/// the reported derivatives are those of the motion). Returns the largest
/// share of its scaled speed or acceleration limit any joint reaches.
fn check_along(t: &Trajectory, l: &Limits, frac: f64) -> f64 {
    const N: usize = 4000;
    let dt = t.duration / N as f64;
    let lim = scaled(l, frac);
    let mut prev = t.sample(0.0);
    assert_eq!(prev.0, t.start);
    assert!(
        prev.1.iter().chain(&prev.2).all(|x| *x == 0.0),
        "not at rest at the start"
    );
    let mut peak: f64 = 0.0;
    for k in 1..=N {
        let s = t.sample(if k == N { t.duration } else { k as f64 * dt });
        for i in 0..6 {
            let (lo, hi) = l.position[i];
            assert!(
                (lo..=hi).contains(&s.0[i]),
                "joint {i} at {} outside its range",
                s.0[i]
            );
            let (v, a) = (s.1[i].abs(), s.2[i].abs());
            assert!(
                v <= lim.speed[i] * (1.0 + 1e-12),
                "joint {i}: speed {v} over {}",
                lim.speed[i]
            );
            assert!(
                a <= lim.accel[i] * (1.0 + 1e-12),
                "joint {i}: accel {a} over {}",
                lim.accel[i]
            );
            let (dq, dv) = ((s.0[i] - prev.0[i]).abs(), (s.1[i] - prev.1[i]).abs());
            assert!(
                dq <= lim.speed[i] * dt * (1.0 + 1e-6) + 1e-12,
                "joint {i} moved {dq} in {dt} s"
            );
            assert!(
                dv <= lim.accel[i] * dt * (1.0 + 1e-6) + 1e-12,
                "joint {i} sped up {dv} in {dt} s"
            );
            peak = peak.max(v / lim.speed[i]).max(a / lim.accel[i]);
        }
        prev = s;
    }
    // The end sample is start + (goal - start), which can differ from goal
    // in the last bit (found by the property test below): reached to 1e-12 rad.
    let reached = |q: &[f64; 6]| q.iter().zip(&t.goal).all(|(x, g)| (x - g).abs() <= 1e-12);
    assert!(
        reached(&prev.0),
        "the goal {:?} is not reached: {:?}",
        t.goal,
        prev.0
    );
    assert!(
        prev.1.iter().chain(&prev.2).all(|x| *x == 0.0),
        "not at rest at the goal"
    );
    assert!(
        reached(&t.sample(t.duration + 1.0).0),
        "does not stay at the goal"
    );
    peak
}

#[test]
fn trajectories_stay_within_limits_and_too_fast_ones_are_refused() {
    let l = limits();
    let a = [0.0, -1.5, 0.0, -1.5, 0.0, 0.0];
    let b = [1.0, -0.5, 1.2, -0.7, -1.57, 1.0];
    let t = Trajectory::fastest(a, b, &l, 0.6).unwrap();
    let dt = 1e-3;
    let mut prev = t.sample(0.0);
    for k in 1..=(t.duration / dt) as usize {
        let s = t.sample(k as f64 * dt);
        for i in 0..6 {
            assert!(s.1[i].abs() <= 0.6 * l.speed[i] + 1e-9, "speed joint {i}");
            assert!(s.2[i].abs() <= 0.6 * l.accel[i] + 1e-9, "accel joint {i}");
            assert!((s.0[i] - prev.0[i]).abs() <= 0.6 * l.speed[i] * dt + 1e-9);
        }
        prev = s;
    }
    assert_eq!(t.sample(t.duration).0, b);
    match Trajectory::new(a, b, t.duration * 0.3, &l).unwrap_err() {
        Error::Limit {
            joint, value, limit, ..
        } => assert!((1..=6).contains(&joint) && value > limit, "{value} <= {limit}"),
        other => panic!("{other:?}"),
    }
    match Trajectory::new(a, [7.0, 0.0, 0.0, 0.0, 0.0, 0.0], 60.0, &l).unwrap_err() {
        Error::JointRange { joint, value, lo, hi } => {
            assert_eq!((joint, value), (1, 7.0));
            assert!(value > hi && lo < hi);
        }
        other => panic!("{other:?}"),
    }
}

proptest! {
    // Seeded, so that every run (and CI) draws the same cases.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(163),
        ..ProptestConfig::default()
    })]

    /// The fastest move is within the limits along its whole length, reaches
    /// its goal, and is not slower than it needs to be: some joint uses at
    /// least 99 % of its (scaled) speed or acceleration limit, and the same
    /// move in 97 % of the time is refused.
    #[test]
    fn the_fastest_trajectory_is_within_the_limits_and_no_slower(
        a in proptest::array::uniform6(-JOINT_RANGE..=JOINT_RANGE),
        b in proptest::array::uniform6(-JOINT_RANGE..=JOINT_RANGE),
        frac in 0.05f64..=1.0,
    ) {
        let l = *LIMITS.get_or_init(limits);
        // A move of 0.3 rad or more takes at least 0.26 s (a wrist at its
        // full 25 rad/s^2), so rounding the duration up to whole
        // milliseconds costs under 1 % of the peak.
        prop_assume!((0..6).any(|i| (a[i] - b[i]).abs() >= 0.3));
        let t = Trajectory::fastest(a, b, &l, frac).unwrap();
        let peak = check_along(&t, &l, frac);
        prop_assert!(peak >= 0.99, "peak {peak} of the limits in {} s", t.duration);
        prop_assert!(Trajectory::new(a, b, 0.97 * t.duration, &scaled(&l, frac)).is_err());
        prop_assert!(Trajectory::new(a, b, t.duration, &scaled(&l, frac)).is_ok());
    }
}

static LIMITS: std::sync::OnceLock<Limits> = std::sync::OnceLock::new();

#[test]
fn the_pick_plan_respects_the_limits_on_every_seed() {
    let l = limits();
    let cfg = PickConfig::default();
    for seed in 0..200 {
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let balls = placement::ball_positions(seed, kind, &PlacementConfig::default()).unwrap();
            let plan = pick::plan_pick(&balls, &cfg).unwrap();
            let mut q = placement::HOME_POSE;
            for (goal, frac) in [
                (plan.approach, cfg.speed_fraction),
                (plan.grasp, cfg.speed_fraction * pick::DESCENT_SHARE),
                (plan.lift, cfg.speed_fraction),
            ] {
                let t = Trajectory::fastest(q, goal, &l, frac).unwrap();
                check_along(&t, &l, frac);
                assert!(
                    Trajectory::new(q, goal, 0.97 * t.duration, &scaled(&l, frac)).is_err(),
                    "seed {seed} {kind:?}: slower than needed ({} s)",
                    t.duration
                );
                q = goal;
            }
        }
    }
}

#[test]
fn a_ball_out_of_reach_or_not_found_ends_the_pick_with_an_error() {
    let cfg = PickConfig::default();
    // The only ball seen lies beyond the arm's reach: it is passed over.
    let err = pick::plan_pick(&[Vector3::new(1.2, 0.0, 0.025)], &cfg).unwrap_err();
    assert!(
        matches!(err, Error::NoBallInReach { seen: 1, nearest_m } if (nearest_m - 1.2).abs() < 1e-9),
        "{err:?}"
    );
    let err = pick::plan_pick(&[], &cfg).unwrap_err();
    assert!(matches!(err, Error::NoBallDetected), "{err:?}");
}

/// Picks seeds `seeds` with one world and brain (reused, as a sweep does).
fn pick_all(kind: BallKind, seeds: std::ops::Range<u64>) -> Vec<PickReport> {
    let mut world = World::load(kind, WorldSpec::Nominal)
        .unwrap()
        .with_camera()
        .unwrap();
    let mut brain = beerpong::brain::player(kind, Default::default(), Planner::Model).unwrap();
    seeds
        .map(|s| run_pick(&mut world, brain.as_mut(), s, &PickConfig::default(), None).unwrap())
        .collect()
}

#[test]
fn picks_succeed_on_20_seeds_with_each_ball_within_the_limits() {
    let handles: Vec<_> = [BallKind::Seed, BallKind::Pingpong]
        .into_iter()
        .map(|kind| std::thread::spawn(move || (kind, pick_all(kind, 500..520))))
        .collect();
    for h in handles {
        let (kind, reports) = h.join().unwrap();
        for r in reports {
            assert!(r.grasped, "{kind:?} seed {}: not grasped: {r:?}", r.seed);
            // Lifted as high as the brain lifts, to 5 mm (the hand's pose).
            let lift = PickConfig::default().lift_height;
            assert!(
                r.lift_m >= lift - 0.005,
                "{kind:?} seed {}: lifted {} m of {lift}",
                r.seed,
                r.lift_m
            );
            assert!(
                r.peak_joint_speed_frac.iter().all(|f| *f <= 1.0),
                "{kind:?} seed {}: {r:?}",
                r.seed
            );
            assert!(r.peak_joint_torque_frac.iter().all(|f| *f <= 1.0));
            assert!(
                r.ee_error_mm < 1.0,
                "{kind:?} seed {}: grip {} mm off",
                r.seed,
                r.ee_error_mm
            );
            let det_err = (Vector3::from(r.ball_detected) - Vector3::from(r.ball_true)).norm();
            assert!(det_err < 1.5e-3);
        }
    }
}

#[test]
fn an_episode_is_reproduced_bit_for_bit_by_its_seed() {
    // Fresh world versus a world that ran another episode first.
    let fresh = pick_all(BallKind::Seed, 7..8).pop().unwrap();
    let reused = pick_all(BallKind::Seed, 6..8).pop().unwrap();
    assert_eq!(fresh.sim_time_s.to_bits(), reused.sim_time_s.to_bits());
    assert_eq!(fresh.lift_m.to_bits(), reused.lift_m.to_bits());
    assert_eq!(
        fresh.peak_tracking_error_rad.to_bits(),
        reused.peak_tracking_error_rad.to_bits()
    );
    assert_eq!(fresh.ball_detected, reused.ball_detected);
}

#[test]
fn cli_pick_writes_json_and_a_video() {
    let dir = tempfile::tempdir().unwrap();
    let video = dir.path().join("pick.mp4");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(["pick", "--seed", "3", "--ball", "pingpong", "--json", "--video"])
        .arg(&video)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "seed",
        "ball_true",
        "ball_detected",
        "grasped",
        "lift_m",
        "ee_error_mm",
        "peak_joint_speed_frac",
        "peak_tracking_error_rad",
        "sim_time_s",
        "wall_time_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["grasped"], true);
    assert_eq!(v["peak_joint_speed_frac"].as_array().unwrap().len(), 6);
    let sim_time = v["sim_time_s"].as_f64().unwrap();
    assert!(sim_time > 1.0, "sim_time_s {sim_time}");
    // The video as a player sees it (ffprobe comes with the ffmpeg package,
    // see .ci/setup): H.264, 640 x 480, 30 fps, one frame per 1/30 s of the
    // simulated episode.
    let p = common::probe_video(
        video.as_ref(),
        "codec_name,nb_read_frames,r_frame_rate,avg_frame_rate,width,height",
    );
    let s = &p["streams"][0];
    assert_eq!(s["codec_name"], "h264", "{p}");
    assert_eq!(
        (s["width"].as_u64(), s["height"].as_u64()),
        (Some(640), Some(480)),
        "{p}"
    );
    assert_eq!(s["r_frame_rate"], "30/1", "{p}");
    assert_eq!(s["avg_frame_rate"], "30/1", "{p}");
    let frames: u64 = s["nb_read_frames"].as_str().unwrap().parse().unwrap();
    // A frame is taken at t = 0 and every 1/30 s after: floor(30 T) + 1,
    // within one frame of 30 T rounded.
    let expected = (sim_time * 30.0).round() as u64;
    assert!(
        frames.abs_diff(expected) <= 1,
        "{frames} frames for {sim_time} s simulated ({expected} at 30 fps)"
    );
}

/// The poses of `b` every `dt`, each checked within `lim`'s speeds and
/// accelerations (the pick of `seed`).
fn poses_within(b: &beerpong::brain::control::Blend, lim: &Limits, dt: f64, seed: u64) -> Vec<[f64; 6]> {
    (0..=(b.duration() / dt).round() as usize)
        .map(|k| {
            let (q, v, a) = b.sample(k as f64 * dt);
            for i in 0..6 {
                assert!(
                    v[i].abs() <= lim.speed[i] * (1.0 + 1e-9),
                    "seed {seed} joint {i} speed"
                );
                assert!(
                    a[i].abs() <= lim.accel[i] * (1.0 + 1e-9),
                    "seed {seed} joint {i} accel"
                );
            }
            q
        })
        .collect()
}

/// The pick's lift blended into a throw's wind-up, for the balls of 200
/// seeds and the wind-ups of both swing shapes (slow and fast, aimed left,
/// ahead and right): within the limits at every millisecond, at the
/// wind-up at its end, sooner than the two moves one after the other; the
/// grip never dips below where it grasped, and until it is 4 cm up it moves
/// sideways (fingers sweeping a neighbouring ball) no more than the lift
/// alone does.
#[test]
fn the_lift_blends_into_every_wind_up_within_the_limits_and_clear_of_the_table() {
    use beerpong::brain::control::Blend;
    use beerpong::brain::kinematics::grip_position;
    let (l, cfg, dt) = (limits(), PickConfig::default(), 1e-3);
    let swings = swings(&l, &[(0.6, -0.25), (1.0, 0.0), (1.0, 0.25)], dt);
    let lim = scaled(&l, cfg.speed_fraction);
    let (mut least_saved, mut worst_side, mut worst_dip) = (f64::INFINITY, 0.0f64, 0.0f64);
    let mut lift_side = 0.0f64;
    for seed in 0..200 {
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let balls = placement::ball_positions(seed, kind, &PlacementConfig::default()).unwrap();
            let plan = pick::plan_pick(&balls, &cfg).unwrap();
            let grasped = grip_position(&plan.grasp);
            for (_, swing) in &swings {
                let b = Blend::fastest(
                    plan.grasp,
                    plan.lift,
                    swing.wind_up,
                    &l,
                    (cfg.speed_fraction, cfg.speed_fraction),
                    dt,
                )
                .unwrap();
                let apart = b.first.duration + b.second.duration;
                least_saved = least_saved.min(apart - b.duration());
                for q in poses_within(&b, &lim, dt, seed) {
                    let p = grip_position(&q) - grasped;
                    worst_dip = worst_dip.min(p.z);
                    if p.z < 0.04 {
                        worst_side = worst_side.max(p.xy().norm());
                    }
                }
                assert_eq!(b.sample(b.duration()).0, swing.wind_up);
                for k in 0..=(b.first.duration / dt).round() as usize {
                    let p = grip_position(&b.first.sample(k as f64 * dt).0) - grasped;
                    if p.z < 0.04 {
                        lift_side = lift_side.max(p.xy().norm());
                    }
                }
            }
        }
    }
    eprintln!(
        "lift into wind-up: at least {least_saved:.3} s saved, sideways {worst_side:.4} m below 4 cm, dip {worst_dip:.5} m; the lift alone {lift_side:.4} m"
    );
    assert!(least_saved > 0.0);
    // Below 4 cm the blend is the lift's own straight joint-space line.
    assert!(worst_side <= lift_side + 1e-4, "{worst_side} m sideways");
    assert!(lift_side <= 0.01, "{lift_side} m sideways");
    assert!(worst_dip >= -1e-6, "{worst_dip} m below the grasp");
}

/// A wrist that reverses at the via point while the shoulder goes on: the
/// wrist's deceleration in the first move and acceleration in the second add
/// up, so starting the second as the first decelerates breaks its limit;
/// the blend eases the first instead, and is still sooner than stopping at
/// the via point.
#[test]
fn a_blend_through_a_reversal_eases_the_first_move_within_the_limits() {
    use beerpong::brain::control::Blend;
    let (l, frac, dt) = (limits(), 0.9, 1e-3);
    let lim = scaled(&l, frac);
    let (a, via, b) = (
        [0.0; 6],
        [0.0, -0.3, 0.0, 0.4, 0.0, 0.0],
        [0.0, -1.3, 0.0, -0.2, 0.0, 0.0],
    );
    let first = Trajectory::fastest(a, via, &l, frac).unwrap();
    let second = Trajectory::fastest(via, b, &l, frac).unwrap();
    let eager = Blend {
        first: first.clone(),
        second: second.clone(),
        second_starts: first.duration - first.accel_time,
    };
    assert!(!eager.within(&lim), "both at the limit, in the same direction");
    let blend = Blend::fastest(a, via, b, &l, (frac, frac), dt).unwrap();
    assert!(blend.within(&lim));
    assert!(blend.first.duration > first.duration, "the first eased");
    assert!(
        blend.duration() < first.duration + second.duration - 0.05,
        "{} s",
        blend.duration()
    );
    assert_eq!(blend.sample(blend.duration()).0, b);
}

/// The descent onto the ball starting as the move over it decelerates, for
/// the balls of 200 seeds, from the parking pose and (on both tables) from
/// the calibration's last pose, where a `play` episode's reach starts: within
/// the limits at every millisecond, at the grasp at its end, sooner than the
/// two moves one after the other; and lower than 6 cm above the grasp
/// (where the fingertips, 27.5 mm beyond the grip point, come down past the
/// seed ball's top) the hand is at most 2 mm further aside than the descent
/// alone takes it (well inside the 8 mm the fingers leave around the ball's
/// widest part on the way down). From the calibration's last pose the
/// straight way over each ball never takes the arm lower than it is there
/// ([`clearance::stays_above`]), so the reach goes straight, not by the
/// parking pose.
#[test]
fn the_descent_blends_into_the_approach_above_the_ball() {
    use beerpong::brain::calibration::{CalibrationConfig, tour};
    use beerpong::brain::knowledge::{Knowledge, PARK_POSE, READY_POSE};
    use beerpong::layout::{Layout, Rack, Table};
    let mut starts = vec![("parked", PARK_POSE)];
    for table in [Table::Seed, Table::Regulation] {
        let k = Knowledge::for_layout(BallKind::Seed, Layout::new(table, Rack::Ten)).unwrap();
        let last = *tour(&k, &CalibrationConfig::default(), READY_POSE, &Default::default())
            .last()
            .unwrap();
        starts.push((
            if table == Table::Seed {
                "toured, seed table"
            } else {
                "toured, regulation"
            },
            last,
        ));
    }
    for (name, start) in starts {
        let (least_saved, worst_aside, worst_excess, lowest_margin) = blended_descents_from(start);
        eprintln!(
            "descent into the approach, {name}: at least {least_saved:.3} s saved; below 6 cm at most {worst_aside:.4} m aside, {worst_excess:.5} m more than the descent alone; the way over the ball at least {lowest_margin:.4} m above the approach's lowest point"
        );
        assert!(least_saved > 0.0, "{name}");
        assert!(worst_excess <= 0.002, "{name}: {worst_excess} m");
        if name != "parked" {
            assert!(
                lowest_margin >= -1e-3,
                "{name}: the reach would go by the parking pose"
            );
        }
    }
}

/// For [`the_descent_blends_into_the_approach_above_the_ball`], over the
/// balls of 200 seeds of both kinds, from `start`: the least time the blend
/// saves, how far aside below 6 cm the hand goes at worst and how much
/// more than the descent alone, and the least margin by which the way over
/// the ball stays above the approach's lowest point.
fn blended_descents_from(start: [f64; 6]) -> (f64, f64, f64, f64) {
    use beerpong::brain::clearance::lowest_point;
    use beerpong::brain::control::Blend;
    use beerpong::brain::kinematics::{Joints, grip_position};
    use beerpong::brain::knowledge::PARK_POSE;
    let (l, cfg, dt) = (limits(), PickConfig::default(), 1e-3);
    let fractions = (cfg.speed_fraction, cfg.speed_fraction * pick::DESCENT_SHARE);
    let lim = scaled(&l, cfg.speed_fraction);
    let (mut least_saved, mut worst_excess, mut worst_aside) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let (mut lowest_margin, mut most_delayed) = (f64::INFINITY, 0.0f64);
    for seed in 0..200 {
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let balls = placement::ball_positions(seed, kind, &PlacementConfig::default()).unwrap();
            let plan = pick::plan_pick(&balls, &cfg).unwrap();
            let b = pick::reach_blend(start, &plan, &l, &cfg, dt).unwrap();
            let fastest = Blend::fastest(start, plan.approach, plan.grasp, &l, fractions, dt).unwrap();
            if start == PARK_POSE {
                assert_eq!(
                    b, fastest,
                    "seed {seed}: from the parking pose the descent is not put off"
                );
            }
            least_saved = least_saved.min(b.first.duration + b.second.duration - b.duration());
            most_delayed = most_delayed.max(b.second_starts - fastest.second_starts);
            let grasped = grip_position(&plan.grasp);
            let aside_low = |q: Joints| {
                let p = grip_position(&q) - grasped;
                if p.z < 0.06 { p.xy().norm() } else { 0.0 }
            };
            let mut blended: f64 = 0.0;
            for q in poses_within(&b, &lim, dt, seed) {
                blended = blended.max(aside_low(q));
            }
            let alone = (0..=1000)
                .map(|k| aside_low(b.second.sample(k as f64 * b.second.duration / 1000.0).0))
                .fold(0.0, f64::max);
            worst_excess = worst_excess.max(blended - alone);
            worst_aside = worst_aside.max(blended);
            assert_eq!(b.sample(b.duration()).0, plan.grasp);
            let at_approach = lowest_point(&plan.approach, 0.0);
            let way = (0..=500).map(|k| {
                let s = k as f64 / 500.0;
                let q: Joints = std::array::from_fn(|i| start[i] + s * (plan.approach[i] - start[i]));
                lowest_point(&q, 0.0)
            });
            lowest_margin = lowest_margin.min(way.fold(f64::INFINITY, f64::min) - at_approach);
        }
    }
    eprintln!("the descent put off by at most {most_delayed:.3} s");
    (least_saved, worst_aside, worst_excess, lowest_margin)
}

/// The reach from where the calibration leaves the arm, played pose by pose
/// in the world's own model (its collision geometry, not the brain's
/// kinematic bounds) for the balls of 60 seeds on each table: until the
/// hand is 6 cm over the grasp, nothing of the arm touches either ball,
/// and nothing touches the ball it is not reaching for at all.
#[test]
fn the_reach_from_the_calibration_touches_no_ball() {
    use beerpong::brain::calibration::{CalibrationConfig, tour};
    use beerpong::brain::kinematics::grip_position;
    use beerpong::brain::knowledge::{Knowledge, READY_POSE};
    use beerpong::layout::{Layout, Rack, Table};
    let (l, cfg, dt) = (limits(), PickConfig::default(), 1e-3);
    for table in [Table::Seed, Table::Regulation] {
        let layout = Layout::new(table, Rack::Ten);
        let k = Knowledge::for_layout(BallKind::Seed, layout).unwrap();
        let start = *tour(&k, &CalibrationConfig::default(), READY_POSE, &Default::default())
            .last()
            .unwrap();
        let mut scene = Scene::load_layout(BallKind::Seed, layout).unwrap();
        for seed in 0..60 {
            let balls = placement::set_up(&mut scene, seed, &PlacementConfig::default()).unwrap();
            let plan = pick::plan_pick(&balls, &cfg).unwrap();
            let other = balls
                .iter()
                .position(|b| (b - plan.target).norm() > 1e-9)
                .unwrap();
            let reach = pick::reach_blend(start, &plan, &l, &cfg, dt).unwrap();
            let grasped = grip_position(&plan.grasp);
            for step in 0..=(reach.duration() / 0.005) as usize {
                let q = reach.sample(step as f64 * 0.005).0;
                let high = grip_position(&q).z - grasped.z >= 0.06;
                scene.set_arm_pose(&q);
                scene.sim.forward().unwrap();
                let ids = &scene.ids;
                for (a, b) in scene.sim.contact_geoms() {
                    for (i, ball) in ids.balls.iter().enumerate() {
                        let with = if a == ball.geom {
                            b
                        } else if b == ball.geom {
                            a
                        } else {
                            continue;
                        };
                        let on_table = with == ids.table_top;
                        assert!(
                            on_table || (i != other && !high),
                            "{table:?}, seed {seed}: ball {i} touched at {:.3} s of the reach",
                            step as f64 * 0.005
                        );
                    }
                }
            }
            if seed == 0 {
                // The check sees a touch: the other ball where the palm is at the grasp.
                scene
                    .place_ball(1 - other, Vector3::new(20.0, 0.0, 0.025))
                    .unwrap();
                scene
                    .place_ball(other, grasped + Vector3::new(0.0, 0.0, 0.03))
                    .unwrap();
                scene.set_arm_pose(&plan.grasp);
                scene.sim.forward().unwrap();
                let g = scene.ids.balls[other].geom;
                let touched = scene.sim.contact_geoms().iter().any(|&(a, b)| a == g || b == g);
                assert!(touched, "{table:?}: a ball in the hand is not seen as touched");
            }
        }
    }
}

/// From where every swing's follow-through stops (slow and fast, aimed
/// left, ahead and right) the move to the parking pose keeps the arm 8 cm
/// above the table, clear of the balls lying there; in a game it parks so
/// after each throw.
#[test]
fn every_follow_through_parks_clear_of_the_table() {
    use beerpong::brain::clearance::move_is_clear;
    use beerpong::brain::knowledge::PARK_POSE;
    let variants = [(0.6, -0.25), (1.0, 0.0), (1.0, 0.25), (0.8, -0.5), (0.8, 0.5)];
    for (name, swing) in swings(&limits(), &variants, 1e-3) {
        let end = swing.follow_through_end();
        assert!(move_is_clear(&end, &PARK_POSE, 0.0, 0.08), "{name}: from {end:?}");
    }
}

/// Every swing shape's swing, for each `(scale, base)` of `variants`: its
/// speeds scaled by `scale` and its base joint's release turned by `base`
/// (rad, aiming left or right); each named for failure messages.
fn swings(l: &Limits, variants: &[(f64, f64)], dt: f64) -> Vec<(String, beerpong::brain::throw::Swing)> {
    use beerpong::brain::throw::{Swing, SwingShape, ThrowConfig};
    let throw = ThrowConfig::default();
    let mut out = Vec::new();
    for shape in SwingShape::all(&throw, l) {
        for &(scale, base) in variants {
            let mut release = shape.release;
            release[0] += base;
            let qd = shape.rate.map(|v| scale * shape.fraction * v);
            let swing = Swing::new(release, qd, l, throw.accel_fraction, dt).unwrap();
            out.push((format!("{:?} x{scale} aimed {base:+}", shape.kind), swing));
        }
    }
    out
}
