//! Physics sanity checks that need no recording: stability errors,
//! determinism, free flight, drag, balls coming to rest in and beside cups,
//! and the grasp weld.

use beerpong::Error;
use beerpong::mujoco::Simulation;
use beerpong::plant::{BallKind, SEED_RACK_CUPS, Scene};
use beerpong::world::scoring::{cup_containing, cup_holding};
use nalgebra::Vector3;

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

fn ball_speed(scene: &Scene, i: usize) -> f64 {
    let da = scene.sim.model().joint_dof_adr(scene.ids.balls[i].joint);
    let v = &scene.sim.qvel()[da..da + 3];
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn an_unstable_setting_is_an_instability_error_not_nan() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stiff.xml");
    std::fs::write(
        &path,
        r#"<mujoco><option timestep="0.05" integrator="Euler"/><worldbody>
             <body><joint name="j" type="hinge" axis="0 1 0" stiffness="1e8" springref="1"/>
               <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.01" mass="0.001"/></body>
           </worldbody></mujoco>"#,
    )
    .unwrap();
    let mut sim = Simulation::from_xml(&path).unwrap();
    let mut outcome = None;
    for _ in 0..10_000 {
        if let Err(e) = sim.step() {
            outcome = Some(e);
            break;
        }
        assert!(
            sim.qpos().iter().chain(sim.qvel()).all(|x| x.is_finite()),
            "NaN leaked"
        );
    }
    let err = outcome.expect("the stiff spring must diverge");
    assert!(matches!(err, Error::Instability { .. }), "{err:?}");
    assert!(sim.qpos().iter().all(|x| x.is_finite()));
}

fn run_2000_steps(scene: &mut Scene) -> (Vec<f64>, Vec<f64>) {
    let rim = scene.sim.site_pose(scene.ids.cups[2].rim).translation.vector;
    scene.place_ball(0, rim + Vector3::new(0.01, 0.0, 0.3)).unwrap();
    scene.set_ball_velocity(1, Vector3::new(0.5, 0.1, 0.0));
    for step in 0..2000 {
        let t = step as f64 * 1e-3;
        for (k, &a) in scene.ids.arm_actuators.iter().enumerate() {
            scene.sim.ctrl_mut()[a.index()] = 0.3 * (t * (1.0 + k as f64)).sin();
        }
        scene.sim.step().unwrap();
    }
    (scene.sim.qpos().to_vec(), scene.sim.qvel().to_vec())
}

#[test]
fn two_runs_from_the_same_state_are_bitwise_equal() {
    let mut a = Scene::load(BallKind::Seed).unwrap();
    let mut b = Scene::load(BallKind::Seed).unwrap();
    let ra = run_2000_steps(&mut a);
    let rb = run_2000_steps(&mut b);
    assert!(ra.0.iter().zip(&rb.0).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(ra.1.iter().zip(&rb.1).all(|(x, y)| x.to_bits() == y.to_bits()));
    // Also on two threads at once, one simulation each.
    let handles: Vec<_> = (0..2)
        .map(|_| {
            std::thread::spawn(|| {
                let mut s = Scene::load(BallKind::Seed).unwrap();
                run_2000_steps(&mut s)
            })
        })
        .collect();
    for h in handles {
        let r = h.join().unwrap();
        assert!(r.0.iter().zip(&ra.0).all(|(x, y)| x.to_bits() == y.to_bits()));
    }
    // And after reset, the same simulation reproduces itself.
    a.sim.reset().unwrap();
    let rc = run_2000_steps(&mut a);
    assert!(rc.0.iter().zip(&ra.0).all(|(x, y)| x.to_bits() == y.to_bits()));
}

/// Launches ball 0 from `p0` with `v0` and records its position each step.
fn flight(kind: BallKind, air: bool, p0: Vector3<f64>, v0: Vector3<f64>, steps: usize) -> Vec<Vector3<f64>> {
    let mut scene = Scene::load(kind).unwrap();
    if !air {
        let mut opt = scene.sim.options();
        opt.density = 0.0;
        opt.viscosity = 0.0;
        scene.sim.set_options(&opt).unwrap();
    }
    scene.place_ball(0, p0).unwrap();
    scene.set_ball_velocity(0, v0);
    (0..steps)
        .map(|_| {
            scene.sim.step().unwrap();
            scene.sim.forward().unwrap();
            scene.true_ball_position(0)
        })
        .collect()
}

#[test]
fn free_flight_without_air_follows_the_parabola() {
    let p0 = Vector3::new(0.8, 0.0, 1.5);
    let v0 = Vector3::new(1.2, 0.3, 1.0);
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let path = flight(kind, false, p0, v0, 500);
        for (i, p) in path.iter().enumerate() {
            let t = (i + 1) as f64 * 1e-3;
            let exact = p0 + v0 * t + 0.5 * G * t * t;
            assert!(
                (p - exact).norm() < 1e-6,
                "{kind:?} t = {t}: off by {}",
                (p - exact).norm()
            );
        }
    }
}

#[test]
fn with_air_the_ball_falls_short_of_the_parabola() {
    let p0 = Vector3::new(0.3, 0.0, 0.6);
    let v0 = Vector3::new(3.0, 0.0, 1.5);
    for (kind, min_short) in [(BallKind::Seed, 0.002), (BallKind::Pingpong, 0.02)] {
        let vacuum = flight(kind, false, p0, v0, 500);
        let air = flight(kind, true, p0, v0, 500);
        let (pv, pa) = (vacuum.last().unwrap(), air.last().unwrap());
        let short = pv.x - pa.x;
        assert!(short > min_short, "{kind:?}: only {short} m short with drag");
    }
}

/// A scene of `kind` with ball 0 placed 0.3 m over cup `k`'s rim, a few
/// millimetres off its axis.
fn ball_above_cup(kind: BallKind, k: usize) -> Scene {
    let mut scene = Scene::load(kind).unwrap();
    let rim = scene.sim.site_pose(scene.ids.cups[k].rim).translation.vector;
    scene
        .place_ball(0, rim + Vector3::new(0.005, -0.004, 0.3))
        .unwrap();
    scene
}

#[test]
fn a_ball_dropped_above_a_cup_comes_to_rest_inside_it() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        for k in 0..SEED_RACK_CUPS {
            let mut scene = ball_above_cup(kind, k);
            scene.sim.step_n(2500).unwrap();
            scene.sim.forward().unwrap();
            let p = scene.true_ball_position(0);
            assert_eq!(
                cup_containing(&scene, &p),
                Some(k),
                "{kind:?} cup {k}: ball at {p:?}"
            );
            assert!(ball_speed(&scene, 0) < 0.01, "{kind:?} cup {k}: still moving");
        }
    }
}

#[test]
fn a_cup_that_holds_a_ball_for_good_keeps_it() {
    // Balls dropped into the front cup at speeds and angles that rattle
    // them off the walls; a fast ping-pong ball bounces out. Once a cup is
    // called holding one for good, it stays inside for the rest of the 3 s,
    // and most were called before they rested.
    let (mut held, mut called_moving) = (0, 0);
    let shots = [
        (0.0, 0.6, -1.5),
        (-0.02, 0.5, -1.0),
        (0.0, 0.0, -2.5),
        (0.01, -0.8, -2.0),
    ];
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        for (dx, vx, vz) in shots {
            let mut scene = Scene::load(kind).unwrap();
            let rim = scene.sim.site_pose(scene.ids.cups[0].rim).translation.vector;
            scene.place_ball(0, rim + Vector3::new(dx, 0.01, 0.08)).unwrap();
            scene.set_ball_velocity(0, Vector3::new(vx, 0.0, vz));
            assert_eq!(cup_holding(&scene, 0), None, "{kind:?}: above the rim");
            let mut holding = None;
            for _ in 0..3000 {
                scene.sim.step().unwrap();
                match holding {
                    None => {
                        holding = cup_holding(&scene, 0);
                        called_moving += usize::from(holding.is_some() && ball_speed(&scene, 0) > 0.01);
                    }
                    Some(k) => {
                        let p = scene.ball_joint_state(0)[0];
                        assert_eq!(
                            cup_containing(&scene, &p),
                            Some(k),
                            "{kind:?} {dx} {vx} {vz}: left at {p:?}"
                        );
                    }
                }
            }
            held += usize::from(holding.is_some());
        }
    }
    assert!(held >= 6, "{held} of 8 held: the test shows little");
    assert!(
        called_moving >= 4,
        "called before the ball rested in {called_moving} of {held}"
    );
}

#[test]
fn a_ball_moving_up_fast_enough_to_leave_is_not_held() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = Scene::load(kind).unwrap();
        let rim = scene.sim.site_pose(scene.ids.cups[0].rim).translation.vector;
        scene.place_ball(0, rim - Vector3::new(0.0, 0.0, 0.05)).unwrap();
        assert_eq!(cup_holding(&scene, 0), Some(0), "{kind:?}: still inside");
        // Enough to climb 5 cm, not twice that: not held.
        scene.set_ball_velocity(0, Vector3::new(0.0, 0.0, (2.0 * 9.81 * 0.06_f64).sqrt()));
        assert_eq!(cup_holding(&scene, 0), None, "{kind:?}: on its way out");
    }
}

#[test]
fn a_ball_dropped_beside_the_cups_rests_on_the_table() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = Scene::load(kind).unwrap();
        let rim = scene.sim.site_pose(scene.ids.cups[3].rim).translation.vector;
        scene
            .place_ball(0, Vector3::new(rim.x, rim.y - 0.15, 0.3))
            .unwrap();
        scene.sim.step_n(4000).unwrap();
        scene.sim.forward().unwrap();
        let p = scene.true_ball_position(0);
        assert_eq!(cup_containing(&scene, &p), None, "{kind:?}: {p:?}");
        assert!(
            (p.z - kind.radius()).abs() < 2e-3,
            "{kind:?}: on the table top, z = {}",
            p.z
        );
    }
}

#[test]
fn the_weld_holds_the_ball_with_the_hand_and_releases_it() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = Scene::load(kind).unwrap();
        // Lift the ball to the grip point of the zero pose.
        let grip = scene.sim.site_pose(scene.ids.grip).translation.vector;
        scene.place_ball(0, grip).unwrap();
        scene.attach_ball(0).unwrap();
        assert!(scene.sim.model().equality_active(scene.ids.grasp));
        let rel0 = scene.sim.body_pose(scene.ids.hand).inverse()
            * nalgebra::Point3::from(scene.true_ball_position(0));
        // Swing the base and wrist for half a second.
        for _ in 0..500 {
            scene.sim.ctrl_mut()[scene.ids.arm_actuators[0].index()] = 1.5;
            scene.sim.ctrl_mut()[scene.ids.arm_actuators[4].index()] = 2.0;
            scene.sim.step().unwrap();
        }
        scene.sim.forward().unwrap();
        let rel = scene.sim.body_pose(scene.ids.hand).inverse()
            * nalgebra::Point3::from(scene.true_ball_position(0));
        assert!(
            (rel - rel0).norm() < 1e-3,
            "{kind:?}: slipped {} m",
            (rel - rel0).norm()
        );
        let moved = (scene.true_ball_position(0) - grip).norm();
        assert!(moved > 0.1, "{kind:?}: ball went with the hand ({moved} m)");
        // Release: the ball leaves the hand.
        scene.release_ball(0).unwrap();
        assert!(!scene.sim.model().equality_active(scene.ids.grasp));
        scene.sim.ctrl_mut().fill(0.0);
        for f in scene.ids.finger_actuators {
            scene.sim.ctrl_mut()[f.index()] = -0.45; // open
        }
        scene.sim.step_n(300).unwrap();
        scene.sim.forward().unwrap();
        let rel = scene.sim.body_pose(scene.ids.hand).inverse()
            * nalgebra::Point3::from(scene.true_ball_position(0));
        assert!(
            (rel - rel0).norm() > 0.05,
            "{kind:?}: ball still in hand after release"
        );
    }
}

#[test]
fn free_flight_matches_an_independent_integration_of_the_drag_law() {
    use beerpong::brain::ballistics::BallState;
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = Scene::load(kind).unwrap();
        let model = scene.flight_model();
        let p0 = Vector3::new(0.2, 0.0, 0.8);
        let v0 = Vector3::new(3.5, 0.2, 2.0);
        let w0 = Vector3::new(0.0, 12.0, -4.0);
        scene.place_ball(0, p0).unwrap();
        scene.set_ball_velocity(0, v0);
        let da = scene.sim.model().joint_dof_adr(scene.ids.balls[0].joint);
        scene.sim.qvel_mut()[da + 3..da + 6].copy_from_slice(w0.as_slice());
        let mut s = BallState {
            pos: p0,
            vel: v0,
            omega: w0,
        };
        let mut worst: f64 = 0.0;
        for _ in 0..600 {
            scene.sim.step().unwrap();
            s = model.step(&s, 1e-3);
            scene.sim.forward().unwrap();
            worst = worst.max((scene.true_ball_position(0) - s.pos).norm());
        }
        // Measured: 2.8e-9 m (seed ball), 2.8e-8 m (ping-pong) over the 0.6 s;
        // 1e-6 m leaves a factor 35 and still shows a drag or spin
        // regression (the drag alone moves the ball > 5e-3 m, below).
        assert!(
            worst < 1e-6,
            "{kind:?}: independent integration off by {worst:e} m"
        );
        // And the drag does matter at this scale.
        let vacuum = p0 + v0 * 0.6 + 0.5 * G * 0.36;
        assert!((vacuum - s.pos).norm() > 5e-3, "{kind:?}");
    }
}

/// A scene steps with Euler while every ball lies still and the hand is
/// empty, and with its model's RK4 while a ball is held or loose
/// (`plant::stepping`); a loose ball's flight is as exact as under RK4
/// throughout.
#[test]
fn the_integrator_is_rk4_only_while_a_ball_is_in_play() {
    use beerpong::io::Command;
    use beerpong::mujoco::Integrator;
    use beerpong::plant::stepping::Stepping;
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let hold = Command::hold(scene.joints().fingers);
    let placement = beerpong::world::placement::PlacementConfig::default();
    beerpong::world::placement::set_up(&mut scene, 0, &placement).unwrap();
    // The balls settle into their contacts with the table.
    for _ in 0..300 {
        scene.step_under(&hold).unwrap();
    }
    assert!(!scene.any_ball_loose());
    scene.step_under(&hold).unwrap();
    assert_eq!(scene.sim.model().integrator(), Integrator::Euler);
    // Held: the arm's motion is the throw's.
    scene.attach_ball(1).unwrap();
    scene.step_under(&hold).unwrap();
    assert_eq!(scene.sim.model().integrator(), Integrator::RK4);
    scene.release_ball(1).unwrap();
    scene.place_ball(1, Vector3::new(0.3, -0.3, 0.025)).unwrap();
    // Thrown: the next steps are RK4, and the flight is the model's.
    let p0 = Vector3::new(0.3, 0.0, 1.2);
    let v0 = Vector3::new(1.0, 0.2, 1.5);
    scene.place_ball(0, p0).unwrap();
    scene.set_ball_velocity(0, v0);
    scene.sim.forward().unwrap();
    let mut reference = Scene::load(BallKind::Seed).unwrap();
    reference.stepping = Stepping::Model;
    reference.sim.qpos_mut().copy_from_slice(scene.sim.qpos());
    reference.sim.qvel_mut().copy_from_slice(scene.sim.qvel());
    reference.sim.forward().unwrap();
    for _ in 0..300 {
        scene.step_under(&hold).unwrap();
        reference.step_under(&hold).unwrap();
        assert_eq!(scene.sim.model().integrator(), Integrator::RK4);
    }
    let off = (scene.true_ball_position(0) - reference.true_ball_position(0)).norm();
    // The arm under Euler does not touch the ball: the flights agree to
    // rounding (measured: 0).
    assert!(off < 1e-9, "flight under switched stepping off by {off:e} m");
}

/// Out of room for contacts or constraint rows, MuJoCo drops some and goes
/// on: the step is then not the model's physics, and it must fail.
#[test]
fn a_step_short_of_contacts_or_constraint_rows_is_an_error() {
    for (size, warning) in [
        (r#"nconmax="2" njmax="100""#, "too many contacts"),
        (r#"nconmax="20" njmax="5""#, "too many constraints"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("crowded.xml");
        let balls: String = (0..4)
            .map(|i| {
                format!(
                    r#"<body pos="{} 0 0.3"><freejoint/><geom type="sphere" size="0.05"/></body>"#,
                    0.2 * i as f64
                )
            })
            .collect();
        std::fs::write(
            &path,
            format!(r#"<mujoco><size {size}/><worldbody><geom type="plane" size="1 1 0.1"/>{balls}</worldbody></mujoco>"#),
        )
        .unwrap();
        let mut sim = Simulation::from_xml(&path).unwrap();
        let err = (0..1000)
            .find_map(|_| sim.step().err())
            .expect("four balls landing overflow the sizes");
        match err {
            Error::SizeExceeded {
                warning: w, limit, ..
            } => {
                assert_eq!(w, warning);
                assert!(limit > 0, "{limit}");
            }
            other => panic!("{other:?}"),
        }
    }
}

/// What one step of [`step_beside_the_whole_scene_under`] left out, and
/// what the whole step found.
#[derive(Debug, Clone, Copy)]
struct StepRecord {
    rack: bool,
    collisions: bool,
    /// The geoms left out of the test where it ran.
    geoms: usize,
    /// The hand held a ball as the step began.
    held: bool,
    /// The whole step's collision test found a contact.
    contact: bool,
}

/// Steps `scene` and a copy of it that never leaves the rack or the
/// collision test out side by side, under `command(k)` at step `k`, `steps`
/// times, their states equal bit for bit after each; returns what each step
/// left out.
fn step_beside_the_whole_scene_under(
    scene: &mut Scene,
    steps: usize,
    command: &dyn Fn(usize) -> beerpong::io::Command,
) -> Vec<StepRecord> {
    use beerpong::plant::contacts::ContactStepping;
    use beerpong::plant::stepping::RackStepping;
    let mut whole = scene.try_clone().unwrap();
    whole.rack_stepping = RackStepping::Always;
    whole.contact_stepping = ContactStepping::Always;
    let bits = |s: &Scene| -> Vec<u64> {
        s.sim
            .qpos()
            .iter()
            .chain(s.sim.qvel())
            .map(|v| v.to_bits())
            .collect()
    };
    let mut left_out = Vec::with_capacity(steps);
    for k in 0..steps {
        let (rack, collisions) = (scene.rack_left_out(), scene.collisions_left_out());
        let geoms = scene.geoms_left_out().len();
        assert!(whole.geoms_left_out().is_empty());
        let held = scene.held_ball().is_some();
        assert!(!whole.rack_left_out() && !whole.collisions_left_out());
        scene.step_under(&command(k)).unwrap();
        whole.step_under(&command(k)).unwrap();
        assert!(bits(scene) == bits(&whole), "the states part at step {k}");
        let contact = whole.sim.ncon() > 0;
        assert!(!(collisions && contact), "step {k} left out a contact");
        left_out.push(StepRecord {
            rack,
            collisions,
            geoms,
            held,
            contact,
        });
    }
    left_out
}

/// [`step_beside_the_whole_scene_under`] under a hold; returns how many of
/// the steps left the rack out.
fn step_beside_the_whole_scene(scene: &mut Scene, steps: usize) -> usize {
    let hold = beerpong::io::Command::hold(scene.joints().fingers);
    let left_out = step_beside_the_whole_scene_under(scene, steps, &|_| hold);
    left_out.iter().filter(|l| l.rack).count()
}

/// A step leaves the collision test out while every ball is apart from all
/// it may touch (`plant::contacts`), and steps as the whole scene does, bit
/// for bit: two balls dropped over the table, the arm turning, are stepped
/// without it until the lower one nears the table top, and bounce on it.
#[test]
fn the_collision_test_is_left_out_only_while_the_balls_are_apart_and_changes_no_bit() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = Scene::load(kind).unwrap();
        scene.place_ball(0, Vector3::new(0.45, -0.2, 0.4)).unwrap();
        scene.place_ball(1, Vector3::new(0.55, 0.25, 0.6)).unwrap();
        assert!(scene.collisions_left_out(), "{kind:?}: both balls start apart");
        let fingers = scene.joints().fingers;
        // The shoulder turns for the first 0.3 s: the arm's speed counts.
        let turn = |k: usize| {
            let mut c = beerpong::io::Command::hold(fingers);
            c.arm_velocity[0] = if k < 300 { 1.0 } else { 0.0 };
            c
        };
        let left_out = step_beside_the_whole_scene_under(&mut scene, 1500, &turn);
        // Bounced on the table top (a ping-pong ball still bouncing).
        for i in 0..2 {
            let z = scene.true_ball_position(i).z;
            assert!((0.0..0.3).contains(&z), "{kind:?}: ball {i} at z = {z}");
        }
        // Apart until the lower ball is within 5 cm and its travel of the
        // table (0.255 s of its 0.28 s fall).
        let apart = left_out.iter().take_while(|l| l.collisions).count();
        assert!((230..270).contains(&apart), "{kind:?}: {apart} steps apart");
        assert!(left_out.iter().any(|l| l.contact), "{kind:?}: no contact");
        // Where the test ran, the arm, the table's legs and the floor were
        // far from the balls.
        let fewest = left_out.iter().filter(|l| !l.collisions).map(|l| l.geoms).min();
        assert!(
            fewest >= Some(10),
            "{kind:?}: at fewest {fewest:?} geoms left out"
        );
    }
}

/// A swing as the brain imagines one (its own model, the other ball far
/// out of reach): the held ball touches nothing while held, so the steps
/// leave the collision test out; after the hand lets go, near the fingers
/// and at the table, they do not; bit for bit the whole steps throughout.
#[test]
fn an_imagined_swing_leaves_the_collision_test_out_while_nothing_can_touch_the_ball() {
    use beerpong::plant::gripper::FINGERS_OPEN;
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = beerpong::brain::knowledge::load_model(kind, beerpong::layout::Table::Seed).unwrap();
        scene.set_arm_pose(&[0.0, -1.2, 0.6, -1.5, -std::f64::consts::FRAC_PI_2, 0.0]);
        scene.sim.forward().unwrap();
        let grip = scene.sim.site_pose(scene.ids.grip).translation.vector;
        scene.place_ball(0, grip).unwrap();
        scene.attach_ball(0).unwrap();
        scene.place_ball(1, Vector3::new(0.0, 0.0, 100.0)).unwrap();
        let closed = scene.joints().fingers;
        // Shoulder and elbow forward for 0.2 s, the fingers opening at
        // 0.15 s; then the arm brakes.
        let swing = |k: usize| {
            let mut c = beerpong::io::Command::hold(if k < 150 { closed } else { FINGERS_OPEN });
            if k < 200 {
                c.arm_velocity[1] = 2.0;
                c.arm_velocity[2] = -2.0;
            }
            c
        };
        let left_out = step_beside_the_whole_scene_under(&mut scene, 1500, &swing);
        assert_eq!(scene.held_ball(), None, "{kind:?}: the hand let go");
        let (held, free): (Vec<StepRecord>, Vec<StepRecord>) = left_out.iter().partition(|l| l.held);
        assert!(held.len() >= 150, "{kind:?}: held for {} steps", held.len());
        assert!(
            held.iter().all(|l| l.collisions),
            "{kind:?}: the held ball could touch something"
        );
        let tested = free.iter().filter(|l| !l.collisions).count();
        let skipped = free.len() - tested;
        assert!(
            tested > 20 && skipped > 20 && free.iter().any(|l| l.contact),
            "{kind:?}: {tested} steps tested and {skipped} left out after the let-go"
        );
        // Near the fingers the test ran without the geoms far from the ball
        // (the table's legs and the floor at least), and with the hand's.
        let near: Vec<usize> = free.iter().filter(|l| !l.collisions).map(|l| l.geoms).collect();
        let all = scene.sim.model().ngeom() - 2;
        assert!(
            near.iter().all(|&n| n >= 5 && n < all),
            "{kind:?}: geoms left out {near:?} of {all}"
        );
    }
}

/// A step leaves the rack out while every ball is clear of it
/// (`plant::stepping::RackStepping`), and steps as the whole scene does,
/// bit for bit; near the rack it steps the whole scene, so a ball dropped
/// into a cup stays there (left out, the cups would not be there to catch
/// it).
#[test]
fn the_rack_is_left_out_only_while_the_balls_are_clear_of_it_and_changes_no_bit() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut scene = ball_above_cup(kind, 1);
        scene.set_ball_velocity(0, Vector3::new(0.0, 0.0, -0.2));
        scene.sim.forward().unwrap();
        assert!(scene.rack_left_out(), "{kind:?}: the ball starts clear");
        let left_out = step_beside_the_whole_scene(&mut scene, 2500);
        let p = scene.true_ball_position(0);
        assert_eq!(cup_containing(&scene, &p), Some(1), "{kind:?}: ball at {p:?}");
        assert!(!scene.rack_left_out(), "{kind:?}: the ball lies in the rack");
        // The fall's first 0.2 s or so, until the ball nears the rack.
        assert!(
            (100..400).contains(&left_out),
            "{kind:?}: {left_out} steps left the rack out"
        );
    }
}

/// A cup moved (a change of the model's values) is stepped where it now
/// stands: the rack's bounds are placed again by the next whole step, so a
/// ball dropped into it outside the rack's old bounds lands in it.
#[test]
fn a_cup_moved_out_of_the_rack_catches_a_ball_dropped_into_it() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let spot = [1.1, 0.0];
    beerpong::world::uncertainty::place_cup(&mut scene, 0, spot).unwrap();
    assert!(scene.sim.fixed_tail_bounds().is_none(), "not yet placed again");
    let height = scene.layout.table.cup().height;
    let rim = Vector3::new(spot[0], spot[1], height);
    scene
        .place_ball(0, rim + Vector3::new(0.005, -0.004, 0.3))
        .unwrap();
    let left_out = step_beside_the_whole_scene(&mut scene, 2500);
    let p = scene.true_ball_position(0);
    assert_eq!(cup_containing(&scene, &p), Some(0), "ball at {p:?}");
    assert!(left_out > 100, "{left_out} steps left the rack out");
}
