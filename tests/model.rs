//! The stock scene loads and matches the seed report's geometry.

use beerpong::mujoco::{JointKind, Model, Simulation};
use beerpong::plant::{ARM_JOINTS, BallKind, Scene};
use nalgebra::{Matrix3, Vector3};

/// Seed, Table 1 (joint 4 at y = 0.027; the report's 0.27 is a typo).
const TABLE1: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [0.0, 0.12, 0.152],
    [0.244, 0.12, 0.152],
    [0.457, 0.027, 0.152],
    [0.457, 0.11, 0.152],
    [0.54, 0.11, 0.152],
];
/// Seed, Table 2: the joint axes omega.
const TABLE2_OMEGA: [[f64; 3]; 6] = [
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
];
/// Seed, Table 2: v = -omega x q.
const TABLE2_V: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [-0.152, 0.0, 0.0],
    [-0.152, 0.0, 0.244],
    [-0.152, 0.0, 0.457],
    [0.0, 0.152, -0.11],
    [-0.152, 0.0, 0.54],
];

#[test]
fn zero_pose_matches_seed_tables_and_m() {
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let scene = Scene::load(kind).unwrap();
        let sim = &scene.sim;
        assert!(sim.qpos().iter().take(6).all(|&q| q == 0.0));
        for (i, &j) in scene.ids.arm_joints.iter().enumerate() {
            let anchor = sim.joint_anchor(j);
            let expected = Vector3::from(TABLE1[i]);
            assert!(
                (anchor - expected).norm() < 1e-6,
                "joint {} at {anchor:?}, Table 1 says {expected:?}",
                i + 1
            );
            let axis = sim.joint_axis(j);
            assert!((axis - Vector3::from(TABLE2_OMEGA[i])).norm() < 1e-9);
            // Table 2's v follows from omega and q.
            let v = -axis.cross(&anchor);
            assert!(
                (v - Vector3::from(TABLE2_V[i])).norm() < 1e-6,
                "joint {} v {v:?}",
                i + 1
            );
        }
        let ee = sim.site_pose(scene.ids.ee);
        let m_pos = Vector3::new(0.54, 0.251, 0.2055);
        let m_rot = Matrix3::new(0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0);
        assert!(
            (ee.translation.vector - m_pos).norm() < 1e-6,
            "ee at {:?}",
            ee.translation
        );
        let rot = ee.rotation.to_rotation_matrix().into_inner();
        assert!((rot - m_rot).norm() < 1e-6, "ee rotation {rot}");
    }
}

#[test]
fn arm_limits_and_masses_follow_the_datasheet() {
    let model = beerpong::plant::world_model(BallKind::Seed, Default::default()).unwrap();
    let speed = [180.0f64, 180.0, 180.0, 360.0, 360.0, 360.0].map(f64::to_radians);
    let torque = [56.0, 56.0, 28.0, 12.0, 12.0, 12.0];
    for (i, name) in ARM_JOINTS.iter().enumerate() {
        let j = model.joint(name).unwrap();
        assert_eq!(model.joint_kind(j), Some(JointKind::Hinge));
        let (lo, hi) = model.joint_range(j).expect("arm joints are limited");
        assert!(
            (lo + 2.0 * std::f64::consts::PI).abs() < 1e-3 && (hi - 2.0 * std::f64::consts::PI).abs() < 1e-3
        );
        let a = model.actuator(name).unwrap();
        assert_eq!(model.actuator_joint(a), Some(j));
        assert!(model.actuator_is_velocity_servo(a));
        let (clo, chi) = model.actuator_ctrl_range(a).unwrap();
        assert!(
            (chi - speed[i]).abs() < 1e-4 && (clo + speed[i]).abs() < 1e-4,
            "{name} speed"
        );
        let (flo, fhi) = model.actuator_force_range(a).unwrap();
        assert_eq!((flo, fhi), (-torque[i], torque[i]), "{name} torque");
    }
    let base = model.body("base").unwrap();
    let arm_mass = model.subtree_mass(base);
    assert!((10.0..12.5).contains(&arm_mass), "arm + hand mass {arm_mass}");
}

#[test]
fn balls_cups_cameras_and_weld_are_as_specified() {
    let seed = Scene::load(BallKind::Seed).unwrap();
    let m = seed.sim.model();
    let b = seed.ids.balls[0];
    assert_eq!(m.geom_size(b.geom)[0], 0.025);
    assert!((m.body_mass(b.body) - 0.06545).abs() < 1e-9);
    // Ellipsoid fluid model on, blunt drag Cd/2, Magnus off.
    let fluid = m.geom_fluid(b.geom);
    assert_eq!(fluid[0], 1.0);
    assert!((fluid[1] - 0.225).abs() < 1e-12);
    assert_eq!(fluid[2], 0.0, "no slender drag on a sphere");
    assert_eq!(fluid[5], 0.0);
    assert!(m.options().density > 1.0 && m.options().viscosity > 0.0);

    let pp = Scene::load(BallKind::Pingpong).unwrap();
    let m = pp.sim.model();
    let b = pp.ids.balls[0];
    assert_eq!(m.geom_size(b.geom)[0], 0.02);
    assert!((m.body_mass(b.body) - 0.0027).abs() < 1e-12);
    let shell = 2.0 / 3.0 * 0.0027 * 0.02f64.powi(2);
    for i in m.body_inertia(b.body) {
        assert!((i - shell).abs() < 1e-12, "inertia {i} vs {shell}");
    }

    let m = seed.sim.model();
    for k in 0..seed.ids.cups.len() {
        let cup = &seed.ids.cups[k];
        let prefix = format!("cup{k}_");
        let walls = m
            .geoms()
            .filter(|&g| m.name(g).is_some_and(|n| n.starts_with(&prefix)))
            .count();
        assert!(
            walls >= 17,
            "a cup is a bottom and at least 16 wall segments, got {walls}"
        );
        let rim = seed.sim.site_pose(cup.rim).translation.vector.z;
        assert!((0.10..=0.12).contains(&rim));
    }
    assert!(!m.equality_active(seed.ids.grasp));
    let (w, h) = m.offscreen_size();
    // As large as the frames rendered at the renderer's samples a pixel
    // (larger images are tiled).
    let k = beerpong::mujoco::SUPERSAMPLING;
    assert_eq!((w, h), (640 * k, 480 * k));
    // The overhead camera looks straight down.
    let (_, cam) = seed.sim.camera_frame(seed.ids.overhead);
    assert!((cam.column(2) - Vector3::z()).norm() < 1e-9);
}

#[test]
fn robot_base_sits_at_table_top_level() {
    let scene = Scene::load(BallKind::Seed).unwrap();
    let m = scene.sim.model();
    let top = scene.sim.geom_pose(scene.ids.table_top);
    let half = m.geom_size(scene.ids.table_top);
    assert!(
        (top.translation.vector.z + half[2]).abs() < 1e-12,
        "table top at z = 0"
    );
    assert!((2.0 * half[0] - 1.83).abs() < 1e-9 && (2.0 * half[1] - 0.89).abs() < 1e-9);
    assert_eq!(scene.sim.body_position(m.body("base").unwrap()), Vector3::zeros());
}

#[test]
fn model_and_simulation_clone_independently() {
    let mut a =
        Simulation::new(beerpong::plant::world_model(BallKind::Seed, Default::default()).unwrap()).unwrap();
    a.step_n(10).unwrap();
    let mut b = a.try_clone().unwrap();
    assert_eq!(a.qpos(), b.qpos());
    assert_eq!(a.time(), b.time());
    b.step_n(10).unwrap();
    assert!(b.time() > a.time());
    let m2 = a.model().clone();
    assert_eq!(m2.nq(), a.model().nq());
}

#[test]
fn a_scene_copied_in_place_steps_on_as_its_original_bit_for_bit() {
    let mut a = Scene::load(BallKind::Seed).unwrap();
    let mut b = Scene::load(BallKind::Seed).unwrap();
    // The original holds a ball (the weld and the held ball's collision
    // masks are model values); the copy has stepped elsewhere.
    let grip = a.sim.site_pose(a.ids.grip).translation.vector;
    a.place_ball(0, grip).unwrap();
    a.attach_ball(0).unwrap();
    a.sim.step_n(20).unwrap();
    b.sim.step_n(50).unwrap();
    b.copy_from(&a).unwrap();
    for s in [&mut a, &mut b] {
        s.sim.step_n(30).unwrap();
        assert_eq!(s.held_ball(), Some(0));
        s.release_ball(0).unwrap();
        s.sim.step_n(200).unwrap();
    }
    assert_eq!(a.sim.qpos(), b.sim.qpos());
    assert_eq!(a.sim.qvel(), b.sim.qvel());
    assert_eq!(a.sim.time(), b.sim.time());
    assert!(b.held_ball().is_none());
}

#[test]
fn types_are_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Model>();
    assert_send_sync::<Simulation>();
    assert_send_sync::<Scene>();
}

#[test]
fn the_world_s_fixed_tail_is_its_rack_and_the_brain_s_model_has_none() {
    for ball in [BallKind::Seed, BallKind::Pingpong] {
        let scene = Scene::load(ball).unwrap();
        let m = scene.sim.model();
        let tail = m.fixed_tail().expect("the rack is last in the world's tree");
        assert_eq!(tail.first_body, m.body("cup0").unwrap().index());
        assert_eq!(tail.first_geom, m.geom("cup0_bottom").unwrap().index());
        // Every body from there on is a cup.
        let cups: Vec<usize> = (0..scene.ids.cups.len())
            .map(|k| m.body(&format!("cup{k}")).unwrap().index())
            .collect();
        assert_eq!(cups, (tail.first_body..m.nbody()).collect::<Vec<_>>());
        let rack = scene.sim.fixed_tail_bounds().expect("placed at load");
        for cup in &scene.ids.cups {
            let rim = scene.sim.site_pose(cup.rim).translation.vector;
            assert_eq!(rack.distance_to(&rim), 0.0, "rim {rim:?} outside {rack:?}");
        }
    }
    let brain =
        beerpong::brain::knowledge::load_model(BallKind::Seed, beerpong::layout::Table::Seed).unwrap();
    assert_eq!(
        brain.sim.model().fixed_tail(),
        None,
        "the brain's model ends with a ball"
    );
}
