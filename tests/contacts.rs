//! Contacts like the real things: the ITTF drop, restitution never above 1
//! over a sweep of impact speeds and angles (1 ms RK4, as the scene runs),
//! the liquid keeping balls in the cups, and rims that can send a ball out
//! or in. `cargo test --release --test contacts -- --nocapture` prints the
//! e-vs-speed table of the README.

use beerpong::Error;
use beerpong::harness::drop_test::{self, DropReport, Surface, Target};
use beerpong::plant::{BallKind, SEED_RACK_CUPS, Scene};
use beerpong::world::scoring::cup_containing;

/// Inner radius of the seed table's cups at the rim.
const CUP_INNER_RADIUS: f64 = 0.037;
use nalgebra::Vector3;

const SPEEDS: [f64; 5] = [1.0, 2.0, 3.0, 4.0, 5.0];
const ANGLES: [f64; 3] = [0.0, 30.0, 60.0];
/// Where within a 1 ms step the contact starts.
const PHASES: [f64; 4] = [0.0, 0.25, 0.5, 0.75];

fn ball_speed(scene: &Scene) -> f64 {
    let da = scene.sim.model().joint_dof_adr(scene.ids.balls[0].joint);
    Vector3::from_column_slice(&scene.sim.qvel()[da..da + 3]).norm()
}

#[test]
fn a_ping_pong_ball_dropped_from_305_mm_onto_the_table_rebounds_230_mm() {
    let r = drop_test::drop_test(BallKind::Pingpong, Surface::Table, drop_test::DEFAULT_HEIGHT_M).unwrap();
    println!("{r}");
    assert_eq!(
        (r.ball, r.surface, r.drop_m),
        (BallKind::Pingpong, Surface::Table, 0.305)
    );
    assert!(
        (r.rebound_m - 0.23).abs() <= 0.01,
        "ITTF 2.1.3: 0.23 ± 0.01 m, got {r}"
    );
    assert!((r.e - (r.rebound_m / r.drop_m).sqrt()).abs() < 1e-12);
    // Higher and lower drops bounce in proportion: the contact's restitution
    // does not depend on the speed (air drag takes a little more from higher).
    for h in [0.1, 0.8] {
        let d = drop_test::drop_test(BallKind::Pingpong, Surface::Table, h).unwrap();
        println!("{d}");
        assert!((0.80..=0.90).contains(&d.e), "{d}");
    }
}

/// For each target, angle and speed: mean, lowest and highest normal e over
/// the contact phases, and the highest energy ratio.
fn sweep(kind: BallKind) -> Vec<(&'static str, f64, f64, [f64; 3], f64)> {
    let mut scene = Scene::load(kind).unwrap();
    let targets = [
        ("table", Target::of(&scene, Surface::Table).unwrap()),
        ("rim top", Target::of(&scene, Surface::Rim).unwrap()),
        ("wall side", Target::cup_wall_outside(&scene, 0).unwrap()),
    ];
    let mut rows = vec![];
    for (name, target) in &targets {
        for angle in ANGLES {
            for v in SPEEDS {
                let mut es = vec![];
                let mut worst_energy: f64 = 0.0;
                for phase in PHASES {
                    let i = drop_test::impact_in(&mut scene, target, v, angle, phase).unwrap();
                    assert!(
                        i.energy_ratio <= 1.0 + 1e-9 && i.e_normal <= 1.0,
                        "{kind:?} {name} {v} m/s at {angle}°, phase {phase}: the contact gave energy: {i:?}"
                    );
                    es.push(i.e_normal);
                    worst_energy = worst_energy.max(i.energy_ratio);
                }
                let mean = es.iter().sum::<f64>() / es.len() as f64;
                let lo = es.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = es.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                rows.push((*name, angle, v, [mean, lo, hi], worst_energy));
            }
        }
    }
    rows
}

fn print_table(kind: BallKind, rows: &[(&str, f64, f64, [f64; 3], f64)]) {
    println!("{kind:?}: normal e (mean [min, max] over 4 contact phases), 1 ms RK4, no air");
    let mut head = format!("{:<10} {:>5}", "surface", "angle");
    for v in SPEEDS {
        head += &format!(" | {v:>14} m/s");
    }
    println!("{head} | max E out/in");
    for chunk in rows.chunks(SPEEDS.len()) {
        let mut line = format!("{:<10} {:>4}°", chunk[0].0, chunk[0].1);
        for (_, _, _, [m, lo, hi], _) in chunk {
            line += &format!(" | {m:.3} [{lo:.3}, {hi:.3}]");
        }
        let e_max = chunk.iter().map(|r| r.4).fold(0.0, f64::max);
        println!("{line} | {e_max:.3}");
    }
}

#[test]
fn no_contact_returns_more_energy_than_it_received() {
    for kind in [BallKind::Pingpong, BallKind::Seed] {
        let rows = sweep(kind);
        print_table(kind, &rows);
        if kind == BallKind::Pingpong {
            // Speed-independent: the mean normal e on the table and on the
            // walls is the same at 1 and at 5 m/s.
            // Within the spread over contact phases (about ±0.02 on the
            // table, ±0.04 on a wall).
            for (name, nominal, tol) in [("table", 0.90, 0.02), ("wall side", 0.60, 0.04)] {
                for angle in ANGLES {
                    let means: Vec<f64> = rows
                        .iter()
                        .filter(|r| r.0 == name && r.1 == angle)
                        .map(|r| r.3[0])
                        .collect();
                    for m in &means {
                        assert!(
                            (m - nominal).abs() < tol,
                            "{name} at {angle}°: e {means:?} vs {nominal}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_seed_ball_is_nearly_dead_as_stated_in_contacts_seed_xml() {
    let r = drop_test::drop_test(BallKind::Seed, Surface::Table, drop_test::DEFAULT_HEIGHT_M).unwrap();
    println!("{r}");
    assert!(r.rebound_m < 0.005, "stated: 2 mm from 0.305 m, got {r}");
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let table = Target::of(&scene, Surface::Table).unwrap();
    for v in SPEEDS {
        let i = drop_test::impact_in(&mut scene, &table, v, 0.0, 0.0).unwrap();
        let stated = if v <= 1.0 { 0.0..=0.03 } else { 0.07..=0.14 };
        assert!(stated.contains(&i.e_normal), "{v} m/s: e = {}", i.e_normal);
    }
}

#[test]
fn a_ball_dropped_onto_the_liquid_stays_there() {
    for kind in [BallKind::Pingpong, BallKind::Seed] {
        for h in [0.05, 0.305, 1.0] {
            let r = drop_test::drop_test(kind, Surface::Liquid, h).unwrap();
            println!("{r}");
            assert_eq!(r.rebound_m, 0.0, "{r}");
        }
    }
}

/// Ball 0 of `kind` coming into cup `k` as a throw does: `speed` m/s at
/// `angle_deg` from the vertical, aimed at the cup's axis at rim height.
fn throw_into_cup(kind: BallKind, k: usize, speed: f64, angle_deg: f64) -> (Scene, Vector3<f64>) {
    let mut scene = Scene::load(kind).unwrap();
    let rim = scene.sim.site_pose(scene.ids.cups[k].rim).translation.vector;
    let a = angle_deg.to_radians();
    let v = speed * Vector3::new(a.sin(), 0.0, -a.cos());
    // Start 2 cm along the path before the rim plane, on the cup's axis there.
    scene
        .place_ball(
            0,
            rim + Vector3::new(0.0, 0.0, kind.radius()) - v.normalize() * 0.02,
        )
        .unwrap();
    scene.set_ball_velocity(0, v);
    scene.sim.step_n(3000).unwrap();
    scene.sim.forward().unwrap();
    let p = scene.true_ball_position(0);
    (scene, p)
}

#[test]
fn a_ball_that_reaches_the_liquid_comes_to_rest_in_its_cup() {
    for kind in [BallKind::Pingpong, BallKind::Seed] {
        for k in 0..SEED_RACK_CUPS {
            for (speed, angle) in [(2.0, 0.0), (4.0, 20.0)] {
                let (scene, p) = throw_into_cup(kind, k, speed, angle);
                assert_eq!(
                    cup_containing(&scene, &p),
                    Some(k),
                    "{kind:?} cup {k}, {speed} m/s at {angle}°: ball at {p:?}"
                );
                assert!(ball_speed(&scene) < 0.01, "{kind:?} cup {k}: still moving");
                let base = scene.sim.site_pose(scene.ids.cups[k].base).translation.vector;
                // It floats (ping-pong) or lies on the bottom under the
                // liquid (seed), within the liquid's 37 mm.
                let bottom = p.z - kind.radius() - base.z;
                assert!(
                    (0.0..0.037).contains(&bottom),
                    "{kind:?} cup {k}: bottom {bottom} m up"
                );
            }
        }
    }
}

/// Ball 0 of the ping-pong scene sent at the rim of cup 0 that faces the
/// robot, touching its top at `edge_x` with its centre `alpha_deg` off the
/// vertical towards `side` (-1: out of the cup, +1: into it), with velocity
/// `v`; returns the scene after 4 s and the highest x the ball reached.
fn at_the_rim(edge_x: f64, side: f64, alpha_deg: f64, v: Vector3<f64>) -> (Scene, f64) {
    let mut scene = Scene::load(BallKind::Pingpong).unwrap();
    let rim = scene.sim.site_pose(scene.ids.cups[0].rim).translation.vector;
    let r = BallKind::Pingpong.radius();
    let a = alpha_deg.to_radians();
    let touch = Vector3::new(edge_x, rim.y, rim.z) + r * Vector3::new(side * a.sin(), 0.0, a.cos());
    scene.place_ball(0, touch - v.normalize() * 0.03).unwrap();
    scene.set_ball_velocity(0, v);
    let mut max_x = f64::NEG_INFINITY;
    for _ in 0..4000 {
        scene.sim.step().unwrap();
        let qa = scene.sim.model().joint_qpos_adr(scene.ids.balls[0].joint);
        max_x = max_x.max(scene.sim.qpos()[qa]);
    }
    scene.sim.forward().unwrap();
    (scene, max_x)
}

#[test]
fn a_ball_that_hits_the_outer_edge_of_a_rim_bounces_out() {
    let scene = Scene::load(BallKind::Pingpong).unwrap();
    let rim = scene.sim.site_pose(scene.ids.cups[0].rim).translation.vector;
    // The outer edge of the wall facing the robot, 2 m/s forward and down.
    let outer = rim.x - CUP_INNER_RADIUS - 0.003;
    let (scene, max_x) = at_the_rim(outer, -1.0, 30.0, Vector3::new(2.0, 0.0, -2.0));
    let p = scene.true_ball_position(0);
    assert_eq!(cup_containing(&scene, &p), None, "ended in a cup: {p:?}");
    assert!(
        max_x < rim.x - CUP_INNER_RADIUS,
        "it crossed the rim: x up to {max_x}"
    );
    assert!(
        p.x < outer && (p.z - BallKind::Pingpong.radius()).abs() < 3e-3,
        "back on the table in front of the cups: {p:?}"
    );
}

#[test]
fn a_ball_that_hits_the_inner_edge_of_a_rim_drops_in() {
    let scene = Scene::load(BallKind::Pingpong).unwrap();
    let rim = scene.sim.site_pose(scene.ids.cups[0].rim).translation.vector;
    let inner = rim.x - CUP_INNER_RADIUS;
    for v in [Vector3::new(1.0, 0.0, -3.0), Vector3::new(2.0, 0.0, -2.0)] {
        let (scene, _) = at_the_rim(inner, 1.0, 30.0, v);
        let p = scene.true_ball_position(0);
        assert_eq!(cup_containing(&scene, &p), Some(0), "{v:?}: ball at {p:?}");
        assert!(ball_speed(&scene) < 0.01, "{v:?}: still moving");
    }
}

#[test]
fn a_ball_dropped_onto_a_rim_bounces_less_than_on_the_table() {
    for kind in [BallKind::Pingpong, BallKind::Seed] {
        let rim = drop_test::drop_test(kind, Surface::Rim, 0.305).unwrap();
        let table = drop_test::drop_test(kind, Surface::Table, 0.305).unwrap();
        println!("{rim}\n{table}");
        assert!(rim.rebound_m <= table.rebound_m + 1e-3, "{rim} vs {table}");
        if kind == BallKind::Pingpong {
            // Stated in contacts_pingpong.xml: contact e = 0.60 (the air
            // takes a little more).
            assert!((0.53..=0.60).contains(&rim.e), "{rim}");
        }
    }
}

#[test]
fn drop_heights_outside_0_to_5_m_are_refused() {
    for h in [0.0, -0.1, 5.001, f64::NAN, f64::INFINITY] {
        match drop_test::drop_test(BallKind::Pingpong, Surface::Table, h) {
            Err(Error::InvalidArgument { name, value, .. }) => {
                assert_eq!(name, "height");
                assert_eq!(value, h.to_string());
            }
            other => panic!("height {h}: {other:?}"),
        }
    }
    let mut scene = Scene::load(BallKind::Pingpong).unwrap();
    let table = Target::of(&scene, Surface::Table).unwrap();
    for (v, angle, phase, what) in [
        (0.0, 0.0, 0.0, "speed"),
        (f64::NAN, 0.0, 0.0, "speed"),
        (1.0, 90.0, 0.0, "angle"),
        (1.0, 0.0, 1.0, "phase"),
    ] {
        let err = drop_test::impact_in(&mut scene, &table, v, angle, phase).unwrap_err();
        assert!(
            matches!(err, Error::InvalidArgument { name, .. } if name == what),
            "{err:?}"
        );
    }
    // The highest allowed drop, the fastest impact (about 7 m/s with air).
    let r = drop_test::drop_test(BallKind::Pingpong, Surface::Table, 5.0).unwrap();
    println!("{r}");
    assert!(r.e > 0.5 && r.e <= 1.0, "{r}");
}

#[test]
fn the_drop_report_has_the_documented_json_fields() {
    let r = DropReport {
        ball: BallKind::Seed,
        surface: Surface::Rim,
        drop_m: 0.305,
        rebound_m: 0.1,
        e: (0.1f64 / 0.305).sqrt(),
    };
    let v = serde_json::to_value(r).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys.len(), 5);
    for k in ["ball", "surface", "drop_m", "rebound_m", "e"] {
        assert!(keys.contains(&k), "{keys:?}");
    }
    assert_eq!(v["ball"], "seed");
    assert_eq!(v["surface"], "rim");
    use clap::ValueEnum;
    let names: Vec<String> = Surface::value_variants()
        .iter()
        .map(|s| s.to_possible_value().unwrap().get_name().to_owned())
        .collect();
    assert_eq!(names, ["table", "rim", "liquid"]);
}

#[test]
fn cli_drop_test_prints_the_documented_json_and_refuses_bad_heights() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_beerpong"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&["drop-test", "--ball", "pingpong", "--surface", "table", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["ball"].as_str(), v["surface"].as_str()),
        (Some("pingpong"), Some("table"))
    );
    assert_eq!(v["drop_m"].as_f64(), Some(0.305));
    let rebound = v["rebound_m"].as_f64().unwrap();
    assert!((rebound - 0.23).abs() <= 0.01, "{rebound}");
    assert!((v["e"].as_f64().unwrap() - (rebound / 0.305).sqrt()).abs() < 1e-12);
    for bad in ["-1", "0", "nan", "6"] {
        let out = run(&["drop-test", "--height", bad]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains("height"),
            "{bad}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}
