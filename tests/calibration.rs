//! The robot calibrates its overhead camera by showing it the marker on its
//! hand (src/brain/calibration.rs). Ground truth (the camera's pose in the
//! simulation) is read here to judge the result only.

mod common;
use beerpong::brain::calibration::{self, Calibration, CalibrationConfig};
use beerpong::brain::perception;
use beerpong::brain::vision::{DetectorConfig, PinholeCamera};
use beerpong::harness::{evaluation, run_calibration};
use beerpong::plant::{BallKind, NUM_BALLS, Scene};
use beerpong::world::World;
use common::world_with_moved_camera;
use nalgebra::{Rotation3, Vector3};

fn calibrate(world: &mut World, seed: u64) -> Calibration {
    let t = std::time::Instant::now();
    let cal = run_calibration(world, seed, &CalibrationConfig::default()).unwrap();
    eprintln!(
        "calibration: {:.2} s simulated in {:.2} s",
        world.truth().sim.time(),
        t.elapsed().as_secs_f64()
    );
    cal
}

fn world(scene: Scene) -> World {
    World::new(scene).with_camera().unwrap()
}

/// The camera as the simulation has it (ground truth).
fn true_camera(scene: &Scene, cam: &PinholeCamera) -> PinholeCamera {
    PinholeCamera::from_model(&scene.sim, scene.ids.overhead, cam.width, cam.height)
}

/// Position error (m) and rotation error (degrees) of `cam` against `truth`.
fn pose_error(cam: &PinholeCamera, truth: &PinholeCamera) -> (f64, f64) {
    let dr = Rotation3::from_matrix(&(cam.rotation.transpose() * truth.rotation));
    ((cam.position - truth.position).norm(), dr.angle().to_degrees())
}

fn report(what: &str, cal: &Calibration, truth: &PinholeCamera) -> (f64, f64) {
    let (dp, da) = pose_error(&cal.camera, truth);
    eprintln!(
        "{what}: {} poses, rms {:.4} px, position error {:.4} mm, rotation error {:.5} deg; position {:?}",
        cal.poses_used,
        cal.rms_px,
        dp * 1e3,
        da,
        cal.camera.position
    );
    for o in &cal.observations {
        eprintln!(
            "  obs ball {:?} centroid {:?} area ratio {:.3}",
            o.ball, o.centroid, o.area_ratio
        );
    }
    (dp, da)
}

/// Largest table-top error (m) of the ball detector with `camera` over the
/// balls placed for `seed`; every ball must be found.
fn detection_error(world: &mut World, seed: u64, camera: &PinholeCamera) -> f64 {
    world.set_up(seed).unwrap();
    let mut frame = evaluation::capture_true(world, camera.width, camera.height).unwrap();
    frame.camera = camera.clone();
    let scene = world.truth();
    let table_z = evaluation::table_top_z(scene);
    let dets = perception::locate(&frame, scene.ball_kind, table_z, &DetectorConfig::default());
    (0..NUM_BALLS)
        .map(|i| {
            let t = world.truth().true_ball_position(i);
            dets.balls
                .iter()
                .map(|d| (Vector3::from(d.position) - t).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn calibration_recovers_the_stock_camera_pose() {
    let mut world = world(Scene::load(BallKind::Pingpong).unwrap());
    let cal = calibrate(&mut world, 3);
    let truth = true_camera(world.truth(), &cal.camera);
    let (dp, da) = report("stock", &cal, &truth);
    // Measured: 8 of 8 poses, rms 0.048 px, position 0.59 mm, rotation
    // 0.012 deg (the tolerances: under a millimetre and a tenth of the
    // issue's "fraction of a degree").
    assert!(cal.poses_used >= 6);
    assert!(dp < 1e-3, "position error {dp}");
    assert!(da < 0.05, "rotation error {da}");
}

#[test]
fn calibration_finds_a_camera_mount_the_brain_was_not_told_about() {
    // The world's camera sits 5 mm off in x, 4 mm in y, 5 mm low, turned
    // 0.2 deg about its axis and tilted 0.3 deg; the brain still believes
    // the nominal mount.
    let dir = tempfile::tempdir().unwrap();
    world_with_moved_camera(dir.path());
    let mut world =
        world(Scene::from_path(dir.path().join("scene_pingpong.xml"), BallKind::Pingpong).unwrap());
    let cal = calibrate(&mut world, 3);
    let truth = true_camera(world.truth(), &cal.camera);
    let (dp, da) = report("perturbed", &cal, &truth);
    // Measured: 8 poses, rms 0.054 px, position 0.44 mm, rotation 0.013 deg.
    assert!(dp < 1e-3, "position error {dp}");
    assert!(da < 0.05, "rotation error {da}");
    // The nominal pose is off by the perturbation (measured 8.1 mm, 0.36 deg).
    let nominal = calibration::nominal_camera(beerpong::layout::Table::Seed, 640, 480);
    let (np, na) = pose_error(&nominal, &truth);
    eprintln!(
        "nominal: position error {:.3} mm, rotation error {:.4} deg",
        np * 1e3,
        na
    );
    assert!(np > 7e-3 && na > 0.3, "{np} {na}");
    // What that does to the balls on the table.
    let seed = 11;
    let e_nominal = detection_error(&mut world, seed, &nominal);
    let e_cal = detection_error(&mut world, seed, &cal.camera_at(640, 480));
    let e_true = detection_error(&mut world, seed, &truth);
    eprintln!(
        "table error: nominal {:.3} mm, calibrated {:.3} mm, true camera {:.3} mm",
        e_nominal * 1e3,
        e_cal * 1e3,
        e_true * 1e3
    );
    // Measured (worst ball): nominal 15.1 mm, calibrated 0.10 mm, the true
    // camera 0.13 mm (the detector's own error).
    assert!(e_nominal > 5e-3, "{e_nominal}");
    assert!(e_cal < 1e-3, "{e_cal}");
}

#[test]
fn calibration_is_reproducible() {
    let mut a = world(Scene::load(BallKind::Pingpong).unwrap());
    let mut b = world(Scene::load(BallKind::Pingpong).unwrap());
    let (ca, cb) = (calibrate(&mut a, 5), calibrate(&mut b, 5));
    assert_eq!(ca.camera, cb.camera);
    assert_eq!(ca.rms_px.to_bits(), cb.rms_px.to_bits());
    assert_eq!(ca.poses_used, cb.poses_used);
}

/// The calibration's tour never touches a ball lying anywhere the world
/// places them (0.22–0.38 m from the base, ±65°): its first pose was once
/// reached with the elbow dragged along the table, which swept a ball off.
#[test]
fn the_calibration_tour_leaves_the_balls_where_they_lie() {
    use beerpong::brain::knowledge::Knowledge;
    use beerpong::brain::runner::Runner;
    use beerpong::world::uncertainty::WorldSpec;
    let spec = WorldSpec::parse("realistic").unwrap();
    let mut world = World::load(BallKind::Pingpong, spec)
        .unwrap()
        .with_camera()
        .unwrap();
    let spots = [
        (0.22, 60.0),
        (0.26, -57.0),
        (0.30, 30.0),
        (0.30, -25.0),
        (0.38, 62.0),
        (0.38, -62.0),
    ];
    for pair in spots.chunks(2) {
        // The world drawn for the episode in which it happened.
        world.set_up(9665182471527586683).unwrap();
        let r = BallKind::Pingpong.radius();
        let placed: Vec<Vector3<f64>> = pair
            .iter()
            .map(|(rho, deg)| {
                let a = f64::to_radians(*deg);
                Vector3::new(rho * a.cos(), rho * a.sin(), r)
            })
            .collect();
        for (i, p) in placed.iter().enumerate() {
            world.truth_mut().place_ball(i, *p).unwrap();
        }
        let knowledge = Knowledge::load(BallKind::Pingpong).unwrap();
        let mut runner = Runner::new(&mut world, knowledge.limits);
        runner.wait(0.1).unwrap();
        calibration::calibrate(
            &mut runner,
            &knowledge,
            &CalibrationConfig::default(),
            &Default::default(),
        )
        .unwrap();
        for (i, p) in placed.iter().enumerate() {
            let moved = (world.truth().true_ball_position(i) - p).xy().norm();
            assert!(moved < 1e-3, "ball {i} at {p:?} moved {moved} m");
        }
    }
}

/// Largest error (m) on the plane z = `z` of points seen through `camera`
/// against where they are, over the region `x`, `y` (m): each point as
/// the true camera images it, back-projected with `camera`.
fn plane_error(camera: &PinholeCamera, truth: &PinholeCamera, x: (f64, f64), y: (f64, f64), z: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..=8 {
        for j in 0..=8 {
            let p = Vector3::new(
                x.0 + (x.1 - x.0) * i as f64 / 8.0,
                y.0 + (y.1 - y.0) * j as f64 / 8.0,
                z,
            );
            let uv = truth.project(&p).expect("in front of the camera");
            let seen = camera.back_project(uv, z).expect("meets the plane");
            worst = worst.max((seen - p).norm());
        }
    }
    worst
}

#[test]
fn the_calibration_holds_at_the_far_end_of_the_regulation_table() {
    // The marker is shown within the arm's reach, at the near end; the
    // cups stand 2.0-2.3 m away, 1 m beyond the camera's axis.
    use beerpong::layout::{Layout, Rack, Table};
    let layout = Layout::new(Table::Regulation, Rack::Ten);
    let mut world = world(Scene::load_layout(BallKind::Seed, layout).unwrap());
    let cal = calibrate(&mut world, 3);
    let truth = true_camera(world.truth(), &cal.camera);
    let (dp, da) = report("regulation", &cal, &truth);
    let scene = world.truth();
    let table_z = evaluation::table_top_z(scene);
    let rim_z = table_z + 0.117;
    let near = plane_error(&cal.camera, &truth, (0.15, 0.4), (-0.25, 0.25), table_z);
    let far = plane_error(&cal.camera, &truth, (1.95, 2.35), (-0.25, 0.25), rim_z);
    eprintln!(
        "regulation: position {:.2} mm, rotation {:.4} deg; plane error near {:.2} mm, at the rack's rims {:.2} mm",
        dp * 1e3,
        da,
        near * 1e3,
        far * 1e3
    );
    // Measured: 7 poses, rms 0.058 px, position 1.2 mm, rotation 0.028
    // deg; 0.22 mm near, 0.75 mm at the rims 2 m away.
    assert!(near < 1e-3, "{near}");
    assert!(far < 2e-3, "{far}");
}
