//! The equipment files in `mjcf/` are what `plant::equipment` generates
//! from the rules (`layout`): tables, racks and cameras stay in step with
//! the nominal layout the brain is told. `BEERPONG_WRITE_MJCF=1` rewrites
//! them after a change to the generator.

use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::{BallKind, Scene, equipment};
use std::path::Path;

#[test]
fn the_equipment_files_are_what_the_generator_writes() {
    let write = std::env::var_os("BEERPONG_WRITE_MJCF").is_some();
    for (name, text) in equipment::all_files() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf").join(&name);
        if write {
            std::fs::write(&path, &text).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == text,
            "{name} differs from its generator (BEERPONG_WRITE_MJCF=1 rewrites it)"
        );
    }
}

#[test]
fn every_layout_loads_with_its_cups_where_the_rules_put_them() {
    for (ball, layout) in every_layout() {
        let scene = Scene::load_layout(ball, layout).unwrap();
        assert_eq!(scene.ids.cups.len(), layout.cup_count());
        for (cup, [x, y]) in scene.ids.cups.iter().zip(layout.spots()) {
            let rim = scene.sim.site_pose(cup.rim).translation.vector;
            assert!((rim.x - x).abs() < 1e-9 && (rim.y - y).abs() < 1e-9);
            assert!((rim.z - layout.table.cup().height).abs() < 1e-9);
        }
    }
}

/// Every ball on every table with either stock rack.
fn every_layout() -> Vec<(BallKind, Layout)> {
    let mut all = Vec::new();
    for ball in [BallKind::Seed, BallKind::Pingpong] {
        for table in [Table::Seed, Table::Regulation] {
            for rack in [Rack::Six, Rack::Ten] {
                all.push((ball, Layout::new(table, rack)));
            }
        }
    }
    all
}

/// Every geom pair of two bodies collides by its masks or not.
fn bodies_can_touch(m: &beerpong::mujoco::Model, a: &str, b: &str) -> bool {
    let (a, b) = (m.body(a).unwrap(), m.body(b).unwrap());
    let geoms = |body| m.geoms().filter(move |g| m.geom_body(*g) == body);
    geoms(a).any(|ga| {
        let (ta, aa) = m.geom_collision(ga);
        geoms(b).any(|gb| {
            let (tb, ab) = m.geom_collision(gb);
            (ta & ab) != 0 || (tb & aa) != 0
        })
    })
}

#[test]
fn the_excluded_body_pairs_are_pairs_whose_masks_never_let_them_touch() {
    // The root files exclude these pairs so that MuJoCo does not test
    // them; if a mask changed so that one of them could touch, the
    // exclusion would drop real contacts.
    for (ball, layout) in every_layout() {
        let m = beerpong::plant::world_model(ball, layout).unwrap();
        let cups: Vec<String> = (0..layout.cup_count()).map(equipment::cup_body).collect();
        for body in equipment::ROBOT_BODIES {
            assert!(!bodies_can_touch(&m, "world", body), "{body}");
        }
        for (k, cup) in cups.iter().enumerate() {
            assert!(!bodies_can_touch(&m, "world", cup), "{cup}");
            for other in &cups[k + 1..] {
                assert!(!bodies_can_touch(&m, cup, other), "{cup} {other}");
            }
            // And the balls still touch every cup.
            assert!(bodies_can_touch(&m, "ball0", cup), "{cup}");
        }
    }
}

#[test]
fn the_robot_bodies_are_every_body_of_the_robot() {
    let m = beerpong::plant::world_model(BallKind::Seed, Layout::default()).unwrap();
    let base = m.body("base").unwrap();
    let of_robot = |mut b: beerpong::mujoco::BodyId| loop {
        if b == base {
            return true;
        }
        if b.index() == 0 {
            return false;
        }
        b = m.body_parent(b);
    };
    let robot: Vec<&str> = m
        .bodies()
        .filter(|b| of_robot(*b))
        .filter_map(|b| m.name(b))
        .collect();
    assert_eq!(robot, equipment::ROBOT_BODIES);
}

#[test]
fn a_ball_bouncing_through_the_rack_moves_as_it_would_without_the_exclusions() {
    // The regulation ten: rims touching, so the cups' bounds overlap. The
    // same scene tree with the root's <contact> section removed is the
    // reference; every step must agree bit for bit.
    let layout = Layout::new(Table::Regulation, Rack::Ten);
    let source = beerpong::plant::mjcf::MjcfSource::current();
    let side = equipment::Side::World;
    let (mut vfs, root) = equipment::scene_tree(&source, BallKind::Pingpong, layout, side).unwrap();
    let text = equipment::root_xml(BallKind::Pingpong, layout, side);
    let (a, b) = (
        text.find("  <!-- Body pairs").unwrap(),
        text.find("</contact>\n").unwrap(),
    );
    let plain = format!("{}{}", &text[..a], &text[b + "</contact>\n".len()..]);
    assert!(!plain.contains("exclude"));
    vfs.add("plain.xml", plain.as_bytes()).unwrap();
    let models = [
        source.load(&vfs, &root).unwrap(),
        source.load(&vfs, "plain.xml").unwrap(),
    ];
    let mut scenes: Vec<Scene> = models
        .into_iter()
        .map(|m| Scene::from_model(m, BallKind::Pingpong).unwrap())
        .collect();
    let rim = layout.spots()[4];
    let mut most = 0;
    for s in &mut scenes {
        // Falling onto the rim between two cups, across the rack.
        s.place_ball(0, nalgebra::Vector3::new(rim[0] - 0.3, rim[1] + 0.02, 0.35))
            .unwrap();
        s.set_ball_velocity(0, nalgebra::Vector3::new(1.5, 0.0, 0.0));
    }
    for _ in 0..1500 {
        for s in &mut scenes {
            s.sim.step().unwrap();
        }
        assert_eq!(scenes[0].sim.qpos(), scenes[1].sim.qpos());
        assert_eq!(scenes[0].sim.ncon(), scenes[1].sim.ncon());
        let cups = scenes[0]
            .sim
            .contact_geoms()
            .iter()
            .filter(|(a, b)| {
                let m = scenes[0].sim.model();
                [a, b]
                    .iter()
                    .any(|g| m.name(**g).is_some_and(|n| n.starts_with("cup")))
            })
            .count();
        most = most.max(cups);
    }
    assert!(most > 0, "the ball never touched a cup: the test shows nothing");
}

#[test]
fn the_cups_are_massless_and_a_ball_in_the_rack_moves_as_with_their_masses() {
    // The world sets the masses of its fixed bodies to zero (MuJoCo 2.2
    // would work out the air's nil force on each at every evaluation); the
    // reference puts the compiled masses back. Every step must agree bit
    // for bit, through a ping-pong ball's bounces on the rims.
    let layout = Layout::new(Table::Regulation, Rack::Ten);
    let load = || beerpong::plant::world_model(BallKind::Pingpong, layout).unwrap();
    let compiled = load();
    let fixed = compiled.fixed_trees();
    let cups: Vec<_> = (0..10)
        .map(|k| compiled.body(&format!("cup{k}")).unwrap())
        .collect();
    assert_eq!(fixed, cups, "the fixed trees are the cups, and only they");
    assert!(cups.iter().all(|&c| compiled.body_mass(c) > 0.0));
    let mut scenes = [
        Scene::from_model(load(), BallKind::Pingpong).unwrap(),
        Scene::from_model(load(), BallKind::Pingpong).unwrap(),
    ];
    for &c in &cups {
        assert_eq!(scenes[0].sim.model().body_mass(c), 0.0);
        let (mass, inertia) = (compiled.body_mass(c), compiled.body_inertia(c));
        scenes[1]
            .sim
            .model_values()
            .set_body_inertial(c, mass, inertia)
            .unwrap();
    }
    for s in &mut scenes {
        s.sim.set_constants().unwrap();
    }
    let rim = layout.spots()[4];
    for s in &mut scenes {
        s.place_ball(0, nalgebra::Vector3::new(rim[0] - 0.3, rim[1] + 0.02, 0.35))
            .unwrap();
        s.set_ball_velocity(0, nalgebra::Vector3::new(1.5, 0.0, 0.0));
    }
    let mut touched = false;
    for _ in 0..1500 {
        for s in &mut scenes {
            s.sim.step().unwrap();
        }
        assert_eq!(scenes[0].sim.qpos(), scenes[1].sim.qpos());
        assert_eq!(scenes[0].sim.qvel(), scenes[1].sim.qvel());
        let m = scenes[0].sim.model();
        touched |= scenes[0].sim.contact_geoms().iter().any(|(a, b)| {
            [a, b]
                .iter()
                .any(|g| m.name(**g).is_some_and(|n| n.starts_with("cup")))
        });
    }
    assert!(touched, "the ball never touched a cup: the test shows nothing");
}
