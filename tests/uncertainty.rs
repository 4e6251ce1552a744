//! The world's seeded uncertainty: draws reproducible from the seed, within
//! the file's ranges, written into the world's model only, reported in the
//! episode's JSON, and undone for a nominal episode.

mod common;

use beerpong::Error;
use beerpong::brain::throw::Planner;
use beerpong::harness::drop_test::{self, Surface, Target};
use beerpong::harness::play;
use beerpong::plant::gripper::Gripper;
use beerpong::plant::{BallKind, SEED_RACK_CUPS, Scene};
use beerpong::world::World;
use beerpong::world::placement::{self, PlacementConfig};
use beerpong::world::sensor_noise::EncoderNoise;
use beerpong::world::uncertainty::{self, WorldConfig, WorldDraw, WorldSpec};
use common::{assert_same_flight, assert_same_miss};
use nalgebra::{UnitQuaternion, Vector3};

fn realistic() -> WorldConfig {
    match WorldSpec::parse("realistic").unwrap() {
        WorldSpec::Drawn(c) => *c,
        other => panic!("realistic is drawn: {other:?}"),
    }
}

#[test]
fn draws_are_reproducible_and_within_the_ranges_of_the_file() {
    let c = realistic();
    assert_eq!(c.pingpong.mass_kg, [0.00267, 0.00277], "ITTF T3");
    assert_eq!(c.pingpong.diameter_m, [0.0395, 0.0405], "ITTF T3");
    let a = c.draw(7, BallKind::Pingpong, 6);
    assert_eq!(a, c.draw(7, BallKind::Pingpong, 6), "same seed, same draw");
    assert_ne!(a, c.draw(8, BallKind::Pingpong, 6));
    let inside = |v: f64, r: [f64; 2]| (r[0]..=r[1]).contains(&v);
    for seed in 0..500 {
        let d = c.draw(seed, BallKind::Pingpong, 6);
        assert!(inside(d.ball_mass_kg, c.pingpong.mass_kg));
        assert!(inside(d.ball_diameter_m, c.pingpong.diameter_m));
        assert!(inside(d.drag_coefficient, c.pingpong.drag_coefficient));
        assert!(inside(d.air_density_scale, c.air_density_scale));
        assert!(d.servo_gain_scale.iter().all(|g| inside(*g, c.servo_gain_scale)));
        assert!(d.cup_offsets_m.iter().all(|o| o[0].hypot(o[1]) <= c.cup_jitter_m));
        assert!(inside(d.table_restitution, c.pingpong.table_restitution));
        assert!(inside(d.cup_restitution, c.pingpong.cup_restitution));
        assert!(inside(d.command_latency_s, c.command_latency_s));
        assert!(inside(d.release_jitter_s, c.release_jitter_s));
        assert!(Vector3::from(d.camera_offset_m).norm() <= c.camera_position_error_m);
        assert!(Vector3::from(d.camera_rotation_rad).norm() <= c.camera_angle_error_deg.to_radians() + 1e-15);
        assert!(inside(d.image_noise_sigma, c.image_noise_sigma));
        assert!(inside(d.image_brightness, c.image_brightness));
        assert_eq!(d.encoder, c.encoder);
        let s = c.draw(seed, BallKind::Seed, 6);
        assert_eq!(
            (s.ball_mass_kg, s.ball_diameter_m),
            (0.06545, 0.05),
            "the seed's ball is as given"
        );
        assert_eq!(
            (s.table_restitution, s.cup_restitution),
            (0.0, 0.0),
            "and its dead contact"
        );
    }
    // Bit for bit (Debug prints the shortest round-trip form, -0 apart).
    assert_eq!(
        format!("{a:?}"),
        format!("{:?}", c.draw(7, BallKind::Pingpong, 6))
    );
    let b = c.draw(8, BallKind::Pingpong, 6);
    assert_ne!(a.table_restitution, b.table_restitution);
    assert_ne!(a.cup_restitution, b.cup_restitution);
    assert_ne!(a.command_latency_s, b.command_latency_s);
    assert_ne!(a.release_jitter_s, b.release_jitter_s);
    assert_ne!(a.camera_offset_m, b.camera_offset_m);
    assert_ne!(a.camera_rotation_rad, b.camera_rotation_rad);
    assert_ne!(a.image_noise_sigma, b.image_noise_sigma);
    assert_ne!(a.image_brightness, b.image_brightness);
}

#[test]
fn the_draws_fill_their_ranges() {
    // Uniform draws: over 2000 seeds each comes within 2 % of both ends;
    // the camera's error fills its ball (a uniform ball has 1 - 0.9^3 = 27 %
    // of its points beyond 0.9 R).
    let c = realistic();
    let draws: Vec<WorldDraw> = (0..2000).map(|s| c.draw(s, BallKind::Pingpong, 6)).collect();
    let spans = |f: fn(&WorldDraw) -> f64, r: [f64; 2], name: &str| {
        let (lo, hi) = draws
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let tol = 0.02 * (r[1] - r[0]);
        assert!(lo - r[0] < tol && r[1] - hi < tol, "{name}: {lo}..{hi} of {r:?}");
    };
    spans(
        |d| d.table_restitution,
        c.pingpong.table_restitution,
        "table_restitution",
    );
    spans(
        |d| d.cup_restitution,
        c.pingpong.cup_restitution,
        "cup_restitution",
    );
    spans(|d| d.command_latency_s, c.command_latency_s, "command_latency_s");
    spans(|d| d.release_jitter_s, c.release_jitter_s, "release_jitter_s");
    spans(|d| d.image_noise_sigma, c.image_noise_sigma, "image_noise_sigma");
    spans(|d| d.image_brightness, c.image_brightness, "image_brightness");
    let outer = draws
        .iter()
        .filter(|d| Vector3::from(d.camera_offset_m).norm() > 0.9 * c.camera_position_error_m)
        .count() as f64
        / draws.len() as f64;
    assert!((outer - 0.271).abs() < 0.04, "{outer}");
    let mean = draws
        .iter()
        .map(|d| Vector3::from(d.camera_offset_m))
        .sum::<Vector3<f64>>()
        / draws.len() as f64;
    assert!(mean.norm() < 0.1 * c.camera_position_error_m, "{mean:?}");
    // Angles uniform in [0, max]: mean max / 2, axes without a preferred direction.
    let max = c.camera_angle_error_deg.to_radians();
    let angle = draws
        .iter()
        .map(|d| Vector3::from(d.camera_rotation_rad).norm())
        .sum::<f64>()
        / draws.len() as f64;
    assert!((angle / max - 0.5).abs() < 0.03, "{angle}");
    let axis = draws
        .iter()
        .map(|d| Vector3::from(d.camera_rotation_rad).normalize())
        .sum::<Vector3<f64>>()
        / draws.len() as f64;
    assert!(axis.norm() < 0.08, "{axis:?}");
}

#[test]
fn bad_world_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.toml");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("mjcf")
            .join("realistic.toml"),
    )
    .unwrap();
    std::fs::write(
        &path,
        text.replace("cup_jitter_m = 0.005", "cup_jitter_m = \"x\""),
    )
    .unwrap();
    let err = WorldSpec::parse(path.to_str().unwrap()).unwrap_err();
    assert!(
        matches!(&err, Error::Parse { path: p, line, .. } if p == &path && *line > 0),
        "{err:?}"
    );
    std::fs::write(&path, text.replace("[0.96, 1.04]", "[1.04, 0.96]")).unwrap();
    let err = WorldSpec::parse(path.to_str().unwrap()).unwrap_err();
    assert!(err.to_string().contains("air_density_scale"), "{err}");
    std::fs::write(&path, format!("{text}\nwind = 3.0\n")).unwrap();
    assert!(
        WorldSpec::parse(path.to_str().unwrap()).is_err(),
        "unknown keys are refused"
    );
    assert!(matches!(WorldSpec::parse("/no/such.toml"), Err(Error::Io { .. })));
    for (from, to, field) in [
        (
            "joint_angle_sigma_rad = 1e-4",
            "joint_angle_sigma_rad = -1e-4",
            "encoder.joint_angle_sigma_rad",
        ),
        (
            "finger_angle_sigma_rad = 2e-3",
            "finger_angle_sigma_rad = -2e-3",
            "encoder.finger_angle_sigma_rad",
        ),
        (
            "table_restitution = [0.883, 0.919]",
            "table_restitution = [0.919, 0.883]",
            "pingpong.table_restitution",
        ),
        (
            "cup_restitution = [0.552, 0.574]",
            "cup_restitution = [0.552, 1.2]",
            "pingpong.cup_restitution",
        ),
        (
            "command_latency_s = [0.002, 0.008]",
            "command_latency_s = [0.002, 0.08]",
            "command_latency_s",
        ),
        (
            "command_latency_s = [0.002, 0.008]",
            "command_latency_s = [-0.002, 0.008]",
            "command_latency_s",
        ),
        (
            "release_jitter_s = [0.0, 0.010]",
            "release_jitter_s = [0.010, 0.0]",
            "release_jitter_s",
        ),
        (
            "image_noise_sigma = [1.0, 3.0]",
            "image_noise_sigma = [-1.0, 3.0]",
            "image_noise_sigma",
        ),
        (
            "image_brightness = [0.85, 1.15]",
            "image_brightness = [1.15, 0.85]",
            "image_brightness",
        ),
        (
            "camera_position_error_m = 0.005",
            "camera_position_error_m = -0.005",
            "camera_position_error_m",
        ),
        (
            "camera_angle_error_deg = 0.5",
            "camera_angle_error_deg = 45.0",
            "camera_angle_error_deg",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let err = WorldSpec::parse(path.to_str().unwrap()).unwrap_err();
        assert!(
            matches!(&err, Error::Parse { path: p, .. } if p == &path) && err.to_string().contains(field),
            "{to}: {err}"
        );
    }
    // Every new field is required.
    std::fs::write(&path, text.replace("image_brightness = [0.85, 1.15]", "")).unwrap();
    let err = WorldSpec::parse(path.to_str().unwrap()).unwrap_err();
    assert!(err.to_string().contains("image_brightness"), "{err}");
}

#[test]
fn a_draw_changes_the_world_model_and_a_nominal_episode_puts_it_back() {
    let c = realistic();
    let fresh = Scene::load(BallKind::Pingpong).unwrap();
    let mut scene = Scene::load(BallKind::Pingpong).unwrap();
    scene.world = WorldSpec::Drawn(Box::new(c.clone()));
    placement::set_up(&mut scene, 11, &PlacementConfig::default()).unwrap();
    let d = c.draw(11, BallKind::Pingpong, 6);
    assert_eq!(scene.drawn.as_ref(), Some(&d));
    let (m, b) = (scene.sim.model(), scene.ids.balls[0]);
    assert_eq!(m.body_mass(b.body), d.ball_mass_kg);
    assert_eq!(m.geom_size(b.geom)[0], d.ball_diameter_m / 2.0);
    assert_eq!(m.geom_fluid(b.geom)[1], d.drag_coefficient / 2.0);
    assert_eq!(m.options().density, 1.2 * d.air_density_scale);
    for k in 0..SEED_RACK_CUPS {
        let rim = |s: &Scene| s.sim.site_pose(s.ids.cups[k].rim).translation.vector;
        let shift = rim(&scene) - rim(&fresh);
        let o = d.cup_offsets_m[k];
        assert!(
            (shift - Vector3::new(o[0], o[1], 0.0)).norm() < 1e-12,
            "cup {k}: {shift:?}"
        );
    }
    for (i, a) in scene.ids.arm_actuators.iter().enumerate() {
        let kv0 = fresh.sim.model().actuator_gain(*a);
        assert!((m.actuator_gain(*a) - kv0 * d.servo_gain_scale[i]).abs() < 1e-12);
        assert!(m.actuator_is_velocity_servo(*a), "the bias follows the gain");
    }
    scene.world = WorldSpec::Nominal;
    placement::set_up(&mut scene, 11, &PlacementConfig::default()).unwrap();
    assert_eq!(scene.drawn, None);
    let (m, f) = (scene.sim.model(), fresh.sim.model());
    assert_eq!(m.body_mass(b.body).to_bits(), f.body_mass(b.body).to_bits());
    assert_eq!(m.body_inertia(b.body), f.body_inertia(b.body));
    assert_eq!(m.geom_size(b.geom), f.geom_size(b.geom));
    assert_eq!(m.geom_fluid(b.geom), f.geom_fluid(b.geom));
    assert_eq!(m.options(), f.options());
    for k in 0..SEED_RACK_CUPS {
        let site = scene.ids.cups[k].rim;
        assert_eq!(m.site_offset(site), f.site_offset(site));
    }
}

#[test]
fn a_realistic_episode_reports_its_world_and_reproduces_bit_for_bit() {
    let run = || play::episode(&mut realistic_pingpong_world(), Planner::Model, 5, 2).unwrap();
    let (a, b) = (run(), run());
    assert_eq!(a.world, Some(realistic().draw(5, BallKind::Pingpong, 6)));
    assert_eq!(a.world, b.world);
    assert_same_flight(&a, &b);
    let json: serde_json::Value = serde_json::to_value(&a).unwrap();
    assert!(json["world"]["ball_mass_kg"].as_f64().is_some(), "{json}");
    let nominal = {
        let spec = WorldSpec::Nominal;
        let mut world = World::load(BallKind::Pingpong, spec)
            .unwrap()
            .with_camera()
            .unwrap();
        play::episode(&mut world, Planner::Model, 5, 2).unwrap()
    };
    assert!(serde_json::to_value(&nominal).unwrap().get("world").is_none());
}

/// A sweep plays its episodes one after another on one world: an episode
/// there must be the same seed's episode on a fresh world, bit for bit,
/// whatever ran before it. (Before the model was put back to its stock
/// values ahead of the state's reset, this pair, consecutive in a
/// two-shard sweep of ping-pong episodes, came out 1e-15 m apart: the
/// reset's first solve started from the last episode's draw.)
#[test]
fn a_realistic_episode_after_another_on_the_same_world_is_the_fresh_one_bit_for_bit() {
    let (before, seed, target) = ((17_146_877_070_824_583_018, 4), 15_959_633_193_653_531_241, 0);
    let fresh = play::episode(&mut realistic_pingpong_world(), Planner::Model, seed, target).unwrap();
    let mut reused = realistic_pingpong_world();
    play::episode(&mut reused, Planner::Model, before.0, before.1).unwrap();
    let again = play::episode(&mut reused, Planner::Model, seed, target).unwrap();
    assert_same_miss(&fresh, &again);
    assert_eq!(
        fresh.release.vel.map(f64::to_bits),
        again.release.vel.map(f64::to_bits)
    );
    assert_same_flight(&fresh, &again);
}

/// A ping-pong world of realistic draws, with its camera.
fn realistic_pingpong_world() -> World {
    World::load(BallKind::Pingpong, WorldSpec::parse("realistic").unwrap())
        .unwrap()
        .with_camera()
        .unwrap()
}

/// The stock world's draw with its restitutions replaced.
fn with_restitution(scene: &Scene, table: f64, cup: f64) -> WorldDraw {
    WorldDraw {
        table_restitution: table,
        cup_restitution: cup,
        ..uncertainty::stock_draw(scene).unwrap()
    }
}

/// Normal e of ball 0 against `target` at `speed` m/s, head on, averaged
/// over where in a time step the contact starts (air off).
fn mean_e(scene: &mut Scene, target: &Target, speed: f64) -> f64 {
    let phases = [0.0, 0.25, 0.5, 0.75];
    phases
        .iter()
        .map(|&p| {
            drop_test::impact_in(scene, target, speed, 0.0, p)
                .unwrap()
                .e_normal
        })
        .sum::<f64>()
        / phases.len() as f64
}

#[test]
fn the_ends_of_the_restitution_ranges_give_the_ends_of_the_rebounds() {
    let c = realistic();
    let [lo, hi] = c.pingpong.table_restitution;
    let [cup_lo, cup_hi] = c.pingpong.cup_restitution;
    let mut scene = Scene::load(BallKind::Pingpong).unwrap();
    // The speed of the ITTF drop from 0.305 m.
    let v = (2.0 * 9.81 * 0.305f64).sqrt();
    let measure = |scene: &mut Scene| {
        let drop = drop_test::drop_test_in(scene, Surface::Table, 0.305).unwrap();
        let table = Target::of(scene, Surface::Table).unwrap();
        let wall = Target::cup_wall_outside(scene, 0).unwrap();
        (drop, mean_e(scene, &table, v), mean_e(scene, &wall, 2.0))
    };
    let (stock, stock_table, stock_cup) = measure(&mut scene);
    eprintln!(
        "stock: 0.305 m -> {:.4} m (e = {:.4}); table e {stock_table:.4}, cup wall e {stock_cup:.4}",
        stock.rebound_m, stock.e
    );
    let mut ends = vec![];
    for (e, cup_e) in [(lo, cup_lo), (hi, cup_hi)] {
        let draw = with_restitution(&scene, e, cup_e);
        uncertainty::apply(&mut scene, &draw).unwrap();
        let (drop, table, cup) = measure(&mut scene);
        eprintln!(
            "drawn e {e:.3} / cup {cup_e:.3}: 0.305 m -> {:.4} m with air (e = {:.4}); \
             table e {table:.4}, cup wall e {cup:.4} (no air, mean over 4 phases)",
            drop.rebound_m, drop.e
        );
        // The linear contact's e, as integrated at 1 ms.
        assert!((table - e).abs() < 0.01, "table: {table} for {e}");
        ends.push((drop, table, cup));
    }
    let ((low, t_lo, c_lo), (high, t_hi, c_hi)) = (ends[0], ends[1]);
    // The drawn spread comes out whole: e in proportion, rebound in e².
    assert!(((t_hi / t_lo) / (hi / lo) - 1.0).abs() < 0.005, "{t_lo} {t_hi}");
    assert!(
        ((c_hi / c_lo) / (cup_hi / cup_lo) - 1.0).abs() < 0.01,
        "{c_lo} {c_hi}"
    );
    let ratio = high.rebound_m / low.rebound_m;
    assert!((ratio / (hi / lo).powi(2) - 1.0).abs() < 0.01, "{ratio}");
    assert!(low.rebound_m < stock.rebound_m && stock.rebound_m < high.rebound_m);
    assert!(c_lo < stock_cup && stock_cup < c_hi);
}

#[test]
fn the_drawn_camera_mount_and_release_jitter_reach_the_world() {
    let c = realistic();
    let fresh = Scene::load(BallKind::Pingpong).unwrap();
    let mut scene = Scene::load(BallKind::Pingpong).unwrap();
    let d = c.draw(21, BallKind::Pingpong, 6);
    uncertainty::apply(&mut scene, &d).unwrap();
    scene.sim.forward().unwrap();
    let cam = scene.ids.overhead;
    let (p0, q0) = fresh.sim.model().camera_mount(cam);
    assert_eq!(scene.sim.model().camera_mount(cam), d.camera_mount(p0, q0));
    // The overhead camera hangs from the world body: its pose in the world
    // moves by exactly the drawn error.
    let (a, b) = (fresh.sim.camera_pose(cam), scene.sim.camera_pose(cam));
    let shift = b.translation.vector - a.translation.vector;
    assert!(
        (shift - Vector3::from(d.camera_offset_m)).norm() < 1e-12,
        "{shift:?}"
    );
    let turn = b.rotation * a.rotation.inverse();
    let expected = UnitQuaternion::from_scaled_axis(Vector3::from(d.camera_rotation_rad));
    assert!(turn.angle_to(&expected) < 1e-9, "{turn:?}");
    assert!(
        shift.norm() > 1e-4 && turn.angle() > 1e-4,
        "a draw that moves the camera"
    );
    // The gripper lets go after the nominal latency plus the drawn jitter.
    assert_eq!(scene.gripper.release_jitter, d.release_jitter_s);
    let release_after = |scene: &mut Scene| {
        scene.reset().unwrap();
        scene.attach_ball(0).unwrap();
        let open = [0.0; 3];
        (1..1000)
            .find(|_| {
                Gripper::after_step(scene, &open, &open).unwrap();
                scene.held_ball().is_none()
            })
            .unwrap()
    };
    let nominal_ticks = (0.15f64 / 1e-3).round() as usize;
    let jitter_ticks = ((0.15 + d.release_jitter_s) / 1e-3).round() as usize;
    assert_ne!(nominal_ticks, jitter_ticks);
    assert_eq!(release_after(&mut scene), jitter_ticks);
    assert_eq!(
        scene.gripper.release_latency, 0.15,
        "the nominal the brain knows stays"
    );
    uncertainty::restore(&mut scene).unwrap();
    assert_eq!(scene.gripper.release_jitter, 0.0);
    assert_eq!(release_after(&mut scene), nominal_ticks);
}

#[test]
fn restore_puts_back_every_value_a_realistic_draw_touched_bit_for_bit() {
    let c = realistic();
    for ball in [BallKind::Pingpong, BallKind::Seed] {
        let fresh = Scene::load(ball).unwrap();
        let mut scene = Scene::load(ball).unwrap();
        let d = c.draw(33, ball, 6);
        uncertainty::apply(&mut scene, &d).unwrap();
        let (m, f) = (scene.sim.model(), fresh.sim.model());
        let table = scene.ids.table_top;
        if ball == BallKind::Pingpong {
            assert_ne!(
                m.geom_solref(table),
                f.geom_solref(table),
                "the draw changes the table"
            );
            assert_ne!(
                m.camera_mount(scene.ids.overhead),
                f.camera_mount(scene.ids.overhead)
            );
        } else {
            // The seed ball's dead contact is not drawn.
            assert_eq!(m.geom_solref(table), f.geom_solref(table));
        }
        uncertainty::restore(&mut scene).unwrap();
        let (m, f) = (scene.sim.model(), fresh.sim.model());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for g in f.geoms() {
            let what = format!("{ball:?} geom {:?}", f.name(g));
            assert_eq!(bits(&m.geom_solref(g)), bits(&f.geom_solref(g)), "{what} solref");
            assert_eq!(bits(&m.geom_offset(g)), bits(&f.geom_offset(g)), "{what} offset");
            assert_eq!(bits(&m.geom_size(g)), bits(&f.geom_size(g)), "{what} size");
            assert_eq!(bits(m.geom_fluid(g)), bits(f.geom_fluid(g)), "{what} fluid");
        }
        for b in f.bodies() {
            assert_eq!(m.body_mass(b).to_bits(), f.body_mass(b).to_bits());
            assert_eq!(bits(&m.body_inertia(b)), bits(&f.body_inertia(b)));
        }
        for k in 0..SEED_RACK_CUPS {
            for s in [scene.ids.cups[k].rim, scene.ids.cups[k].base] {
                assert_eq!(bits(&m.site_offset(s)), bits(&f.site_offset(s)));
            }
        }
        for a in f.actuators() {
            assert_eq!(m.actuator_gain(a).to_bits(), f.actuator_gain(a).to_bits());
            assert_eq!(m.actuator_is_velocity_servo(a), f.actuator_is_velocity_servo(a));
        }
        for cam in f.cameras() {
            let ((p, q), (p0, q0)) = (m.camera_mount(cam), f.camera_mount(cam));
            assert_eq!(
                (bits(&p), bits(&q)),
                (bits(&p0), bits(&q0)),
                "{ball:?} camera {:?}",
                f.name(cam)
            );
        }
        assert_eq!(m.options(), f.options());
        assert_eq!(scene.gripper, fresh.gripper);
    }
}

#[test]
fn the_encoder_draw_is_the_files_and_the_nominal_world_has_none() {
    let c = realistic();
    assert!(c.encoder.joint_angle_sigma_rad > 0.0 && c.encoder.finger_angle_sigma_rad > 0.0);
    let d = c.draw(2, BallKind::Seed, 6);
    assert_eq!(d.encoder, c.encoder);
    let json = serde_json::to_value(&d).unwrap();
    for key in [
        "table_restitution",
        "cup_restitution",
        "command_latency_s",
        "release_jitter_s",
        "camera_offset_m",
        "camera_rotation_rad",
        "image_noise_sigma",
        "image_brightness",
    ] {
        assert!(!json[key].is_null(), "{key} in {json}");
    }
    assert_eq!(
        json["encoder"]["joint_angle_sigma_rad"].as_f64(),
        Some(c.encoder.joint_angle_sigma_rad)
    );
    assert_eq!(EncoderNoise::default(), EncoderNoise::NONE);
}
