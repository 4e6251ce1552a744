//! The FFI layer's guarantees: ids are checked against the model they index,
//! options are validated, C enum codes arrive as Rust enums, and sizes never
//! change under a simulation. (That safe code cannot swap a simulation's
//! model is a `compile_fail` doc test on `Simulation`.)

use beerpong::Error;
use beerpong::mujoco::{
    BodyId, Cone, ElementId, EqualityId, EqualityKind, GeomId, Integrator, Model, Simulation, SiteId,
};
use beerpong::plant::{BallKind, Scene};
use std::path::Path;

fn write_xml(dir: &Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("m.xml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Two free spheres joined by a `connect` equality: a constraint that is not a weld.
const CONNECT: &str = r#"<mujoco><worldbody>
  <body name="a" pos="0 0 1"><freejoint/><geom size="0.1"/></body>
  <body name="b" pos="0.3 0 1"><freejoint/><geom size="0.1"/></body>
</worldbody><equality><connect name="c" body1="a" body2="b" anchor="0 0 0"/></equality></mujoco>"#;

#[test]
fn equality_kinds_come_back_as_enums() {
    let scene = Scene::load(BallKind::Seed).unwrap();
    let m = scene.sim.model();
    assert_eq!(m.equality_kind(scene.ids.grasp), Some(EqualityKind::Weld));
    let dir = tempfile::tempdir().unwrap();
    let model = Model::from_xml(write_xml(dir.path(), CONNECT)).unwrap();
    let c: EqualityId = model.equality("c").unwrap();
    assert_eq!(model.equality_kind(c), Some(EqualityKind::Connect));
    let (b1, b2) = model.equality_objects(c);
    assert_eq!(
        (b1, b2),
        (model.body("a").unwrap().index(), model.body("b").unwrap().index())
    );
    assert_eq!(EqualityKind::from_raw(1), Some(EqualityKind::Weld));
    assert_eq!(EqualityKind::from_raw(99), None);
    assert_eq!(EqualityKind::from_raw(-1), None);
}

#[test]
fn a_weld_call_on_another_constraint_kind_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut sim = Simulation::from_xml(write_xml(dir.path(), CONNECT)).unwrap();
    let c = sim.model().equality("c").unwrap();
    let b = sim.model().body("b").unwrap();
    let err = sim.weld_attach(c, b).unwrap_err();
    assert!(
        matches!(&err, Error::WrongEqualityKind { name, expected: "weld", found: "connect" } if name == "c"),
        "{err:?}"
    );
}

#[test]
fn ids_beyond_the_model_are_errors_not_out_of_bounds_access() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let nbody = scene.sim.model().nbody();
    let ghost = BodyId::from_index(nbody + 5);
    let err = scene.sim.weld_attach(scene.ids.grasp, ghost).unwrap_err();
    assert!(
        matches!(err, Error::IndexOutOfRange { kind: "body", index, count } if index == nbody + 5 && count == nbody),
        "{err:?}"
    );
    assert!(
        !scene.sim.model().equality_active(scene.ids.grasp),
        "nothing was switched on"
    );
    let err = scene
        .sim
        .set_geom_collision(GeomId::from_index(100_000), 1, 1)
        .unwrap_err();
    assert!(
        matches!(err, Error::IndexOutOfRange { kind: "geom", .. }),
        "{err:?}"
    );
    let err = scene.sim.site_jacobian(SiteId::from_index(100_000)).unwrap_err();
    assert!(
        matches!(err, Error::IndexOutOfRange { kind: "site", .. }),
        "{err:?}"
    );
    let err = scene.sim.weld_release(EqualityId::from_index(7)).unwrap_err();
    assert!(
        matches!(err, Error::IndexOutOfRange { kind: "equality", .. }),
        "{err:?}"
    );
}

#[test]
fn options_round_trip_and_bad_values_are_refused_unchanged() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let before = scene.sim.options();
    assert_eq!(before.integrator, Integrator::RK4);
    assert_eq!(before.cone, Cone::Elliptic);
    assert!((before.density - 1.2).abs() < 0.1, "{}", before.density);
    let mut opt = before;
    opt.timestep = 5e-4;
    opt.integrator = Integrator::Euler;
    opt.gravity = [0.0, 0.0, -1.62];
    scene.sim.set_options(&opt).unwrap();
    assert_eq!(scene.sim.options(), opt);
    assert_eq!(scene.sim.model().timestep(), 5e-4);
    for (field, bad) in [
        ("timestep", {
            let mut o = opt;
            o.timestep = 0.0;
            o
        }),
        ("timestep", {
            let mut o = opt;
            o.timestep = f64::NAN;
            o
        }),
        ("density", {
            let mut o = opt;
            o.density = -1.0;
            o
        }),
        ("gravity", {
            let mut o = opt;
            o.gravity[2] = f64::INFINITY;
            o
        }),
        ("iterations", {
            let mut o = opt;
            o.iterations = 1001;
            o
        }),
    ] {
        let err = scene.sim.set_options(&bad).unwrap_err();
        assert!(
            matches!(err, Error::InvalidOption { name, .. } if name == field),
            "{err:?}"
        );
        assert_eq!(
            scene.sim.options(),
            opt,
            "a refused change leaves the options as they were"
        );
    }
}

#[test]
fn changed_gravity_changes_the_fall() {
    let fall = |g: f64| {
        let mut scene = Scene::load(BallKind::Seed).unwrap();
        let mut opt = scene.sim.options();
        opt.gravity = [0.0, 0.0, g];
        opt.density = 0.0;
        scene.sim.set_options(&opt).unwrap();
        scene
            .place_ball(0, nalgebra::Vector3::new(0.8, 0.0, 1.5))
            .unwrap();
        scene.sim.step_n(200).unwrap();
        scene.sim.forward().unwrap();
        1.5 - scene.true_ball_position(0).z
    };
    let (earth, moon) = (fall(-9.81), fall(-1.62));
    // 0.2 s of free fall: g t² / 2.
    assert!((earth - 0.5 * 9.81 * 0.04).abs() < 2e-3, "{earth}");
    assert!((moon - 0.5 * 1.62 * 0.04).abs() < 2e-3, "{moon}");
}

#[test]
fn state_cannot_be_copied_between_different_layouts() {
    let dir = tempfile::tempdir().unwrap();
    let mut small = Simulation::from_xml(write_xml(dir.path(), CONNECT)).unwrap();
    let big =
        Simulation::new(beerpong::plant::world_model(BallKind::Seed, Default::default()).unwrap()).unwrap();
    let err = small.copy_state_from(&big).unwrap_err();
    assert!(matches!(err, Error::LayoutMismatch { .. }), "{err:?}");
    // Nor a model's values: MuJoCo would free the destination.
    let err = small.copy_from(&big).unwrap_err();
    assert!(matches!(err, Error::LayoutMismatch { .. }), "{err:?}");
    small.step().expect("still usable");
}
