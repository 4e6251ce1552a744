//! Rendering and the ball detector against the simulator's ground truth.

use beerpong::brain::perception::{self, CameraFrame};
use beerpong::brain::vision::{DetectorConfig, PinholeCamera, detect_balls};
use beerpong::error::Error;
use beerpong::harness::evaluation::{detect_report, table_top_z};
use beerpong::mujoco::{Renderer, View, Window};
use beerpong::plant::{BallKind, Scene};
use beerpong::world::World;
use beerpong::world::placement::{self, PlacementConfig};
use nalgebra::Vector3;
use std::process::Command;

/// The overhead image of a scene a test arranged, with the true camera.
fn capture(scene: &Scene, renderer: &mut Renderer, w: u32, h: u32) -> CameraFrame {
    let (image, _) = renderer
        .render(&scene.sim, scene.ids.overhead, w, h, false)
        .unwrap();
    CameraFrame {
        image,
        camera: PinholeCamera::from_model(&scene.sim, scene.ids.overhead, w, h),
        render_ms: 0.0,
    }
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

#[test]
fn detector_finds_every_ball_to_a_fraction_of_a_millimetre() {
    let cfg = DetectorConfig::default();
    for kind in [BallKind::Seed, BallKind::Pingpong] {
        let mut world = World::new(Scene::load(kind).unwrap()).with_camera().unwrap();
        let mut errors = Vec::new();
        for seed in 1000..1024 {
            let (report, _, _) = detect_report(&mut world, seed, 640, 480, &cfg).unwrap();
            assert_eq!(report.false_positives, 0, "{kind:?} seed {seed}");
            for b in &report.balls {
                errors.push(
                    b.error_mm
                        .unwrap_or_else(|| panic!("{kind:?} seed {seed}: ball at {:?} not found", b.truth)),
                );
            }
        }
        let median = percentile(&mut errors, 0.5);
        let worst = percentile(&mut errors, 1.0);
        assert!(median <= 0.3, "{kind:?}: median error {median:.3} mm");
        assert!(worst <= 1.5, "{kind:?}: worst error {worst:.3} mm");
    }
}

const PINNED_SEED0: [f64; 4] = [
    0.34025916000425704,
    -0.02636178890263949,
    0.18422619584420213,
    -0.28561943221977726,
];

#[test]
fn placement_is_seeded_reachable_and_apart() {
    let cfg = PlacementConfig::default();
    let a = placement::ball_positions(7, BallKind::Seed, &cfg).unwrap();
    let b = placement::ball_positions(7, BallKind::Seed, &cfg).unwrap();
    assert_eq!(a, b, "same seed, same placement");
    let c = placement::ball_positions(8, BallKind::Seed, &cfg).unwrap();
    assert_ne!(a, c);
    for seed in 0..500 {
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let p = placement::ball_positions(seed, kind, &cfg).unwrap();
            for q in &p {
                let rho = q.x.hypot(q.y);
                assert!((cfg.min_radius..=cfg.max_radius).contains(&rho));
                assert!(q.x > 0.0 && q.y.abs() < 0.445 - kind.radius());
                assert_eq!(q.z, kind.radius());
            }
            assert!((p[0] - p[1]).norm() >= 2.0 * kind.radius() + cfg.min_gap);
        }
    }
    // Pinned values: the generator must not drift between machines or releases.
    let p = placement::ball_positions(0, BallKind::Seed, &cfg).unwrap();
    let pinned = PINNED_SEED0;
    for (got, want) in [p[0].x, p[0].y, p[1].x, p[1].y].iter().zip(pinned) {
        assert!((got - want).abs() < 1e-15, "{got} != {want}");
    }
}

#[test]
fn nothing_but_balls_is_reported() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    placement::set_up(&mut scene, 3, &PlacementConfig::default()).unwrap();
    // Balls out of view: robot, hand, cups, table edges remain.
    scene.place_ball(0, Vector3::new(20.0, 0.0, 0.025)).unwrap();
    scene.place_ball(1, Vector3::new(20.0, 1.0, 0.025)).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    for (w, h) in [(640, 480), (320, 240), (1280, 960)] {
        let frame = capture(&scene, &mut renderer, w, h);
        let dets = perception::locate(&frame, BallKind::Seed, 0.0, &DetectorConfig::default());
        assert!(dets.balls.is_empty(), "{w}x{h}: {:?}", dets.balls);
    }
    // Arm stretched out over the table (zero pose), too.
    scene.sim.reset().unwrap();
    scene.place_ball(0, Vector3::new(20.0, 0.0, 0.025)).unwrap();
    scene.place_ball(1, Vector3::new(20.0, 1.0, 0.025)).unwrap();
    let frame = capture(&scene, &mut renderer, 640, 480);
    assert!(
        perception::locate(&frame, BallKind::Seed, 0.0, &DetectorConfig::default())
            .balls
            .is_empty()
    );
}

#[test]
fn a_ball_partly_hidden_by_the_arm_is_located_correctly_or_not_at_all() {
    // Zero pose: the arm lies over the table along +x at y = 0.03 ... 0.25.
    // Slide a ball underneath it across the arm's shadow line.
    let cfg = DetectorConfig::default();
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    let (mut found, mut hidden) = (0, 0);
    for k in 0..60 {
        let y = -0.08 + 0.005 * k as f64;
        scene.sim.reset().unwrap();
        let truth = Vector3::new(0.35, y, 0.025);
        scene.place_ball(0, truth).unwrap();
        scene.place_ball(1, Vector3::new(20.0, 0.0, 0.025)).unwrap();
        let frame = capture(&scene, &mut renderer, 640, 480);
        let dets = detect_balls(&frame.image, &frame.camera, 0.025, 0.0, &cfg);
        assert!(dets.balls.len() <= 1, "y = {y}: {:?}", dets.balls);
        match dets.balls.first() {
            Some(d) => {
                let err = (Vector3::from(d.position) - truth).norm();
                assert!(err < 1.5e-3, "y = {y:.3}: placed {:.2} mm off", err * 1e3);
                found += 1;
            }
            None => hidden += 1,
        }
    }
    assert!(
        found > 5 && hidden > 5,
        "the sweep must cover both cases: {found} found, {hidden} hidden"
    );
}

/// The blob centroids (px) of a ball's silhouette in `img` near `at`.
fn yellow_centroid(img: &image::RgbImage, at: [f64; 2]) -> [f64; 2] {
    let cam = PinholeCamera::from_pose(
        img.width(),
        img.height(),
        45.0,
        Vector3::zeros(),
        nalgebra::Matrix3::identity(),
    );
    let d = detect_balls(img, &cam, 0.025, 0.0, &DetectorConfig::default());
    d.balls
        .iter()
        .map(|b| &b.blob)
        .chain(d.rejected.iter().map(|(b, _)| b))
        .map(|b| b.centroid)
        .min_by(|a, b| {
            (a[0] - at[0])
                .hypot(a[1] - at[1])
                .total_cmp(&(b[0] - at[0]).hypot(b[1] - at[1]))
        })
        .expect("a yellow blob")
}

#[test]
fn a_window_renders_the_pixels_the_full_image_has_there() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    placement::set_up(&mut scene, 5, &PlacementConfig::default()).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    let view = View::Fixed(scene.ids.overhead);
    // Twice the offscreen buffer: the full image is rendered in tiles.
    let (w, h) = (1280, 960);
    assert_eq!(renderer.max_size(), (640, 480));
    let (full, _) = renderer.render_view(&scene.sim, view, w, h, false).unwrap();
    let camera = PinholeCamera::from_model(&scene.sim, scene.ids.overhead, w, h);
    let ball = camera.project(&scene.true_ball_position(0)).unwrap();
    let window = Window::around(ball, 50.0, (w, h), 2).unwrap();
    let (part, _) = renderer
        .render_window(&scene.sim, view, (w, h), window, false)
        .unwrap();
    assert_eq!(part.dimensions(), (window.width, window.height));
    let crop = image::imageops::crop_imm(&full, window.x, window.y, window.width, window.height).to_image();
    // Rasterised through a narrowed frustum the pixels agree but for
    // rounding on a few edges.
    let differ = crop
        .pixels()
        .zip(part.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 2))
        .count();
    assert!(
        differ * 200 < crop.len() / 3,
        "{differ} of {} pixels differ",
        crop.len() / 3
    );
    let (a, b) = (
        yellow_centroid(&full, ball),
        yellow_centroid(&part, [ball[0] - window.x as f64, ball[1] - window.y as f64]),
    );
    let (du, dv) = (b[0] + window.x as f64 - a[0], b[1] + window.y as f64 - a[1]);
    assert!(du.hypot(dv) < 0.01, "centroid moved by ({du:.4}, {dv:.4}) px");
    // A window off the image is refused.
    let off = Window {
        x: 1200,
        y: 0,
        width: 100,
        height: 10,
    };
    let err = renderer
        .render_window(&scene.sim, view, (w, h), off, false)
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::ImageWindow {
                window: [1200, 0, 100, 10],
                full: [1280, 960]
            }
        ),
        "{err:?}"
    );
    // A window of an image much larger than the buffer.
    let far = Window {
        x: 1500,
        y: 900,
        width: 64,
        height: 64,
    };
    let (part, _) = renderer
        .render_window(&scene.sim, view, (2560, 1920), far, false)
        .unwrap();
    assert_eq!(part.dimensions(), (64, 64));
}

/// Pruning a frame's scene for its view (`Renderer::set_pruning`, on by
/// default: the geoms wholly outside the view left out, the floor drawn
/// last) changes no pixel and no depth against MuJoCo's own drawing:
/// windows all over the overhead image (some through the arm held over the
/// table, some through the cups, balls and table edges), the whole
/// broadcast view and its windows, each rendered both ways.
#[test]
fn pruning_a_frame_for_its_view_changes_no_pixel() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    placement::set_up(&mut scene, 5, &PlacementConfig::default()).unwrap();
    // The arm reaching out over the table, into the overhead view.
    scene.set_arm_pose(&[0.3, -0.9, 1.2, -1.9, -1.57, 0.0]);
    scene.sim.forward().unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    let mut both = |view: View, full: (u32, u32), window: Window| {
        let mut frames = [true, false].map(|on| {
            renderer.set_pruning(on);
            renderer
                .render_window(&scene.sim, view, full, window, true)
                .unwrap()
        });
        let [(rgb_pruned, depth_pruned), (rgb_all, depth_all)] = &mut frames;
        let differ = rgb_pruned
            .pixels()
            .zip(rgb_all.pixels())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 0, "{window:?} of {full:?}: {differ} pixels differ");
        let (dc, da) = (depth_pruned.take().unwrap(), depth_all.take().unwrap());
        assert!(
            dc.as_raw() == da.as_raw(),
            "{window:?} of {full:?}: the depth differs"
        );
    };
    let overhead = View::Fixed(scene.ids.overhead);
    for y in (0..960 - 96).step_by(110) {
        for x in (0..1280 - 96).step_by(110) {
            both(
                overhead,
                (1280, 960),
                Window {
                    x,
                    y,
                    width: 96,
                    height: 96,
                },
            );
        }
    }
    both(overhead, (640, 480), Window::full(640, 480));
    let broadcast = View::Fixed(scene.ids.broadcast);
    both(broadcast, (640, 480), Window::full(640, 480));
    for (x, y) in [(0, 0), (300, 200), (520, 380)] {
        both(
            broadcast,
            (640, 480),
            Window {
                x,
                y,
                width: 120,
                height: 100,
            },
        );
    }
}

#[test]
fn window_around_a_point_is_aligned_and_cut_to_the_image() {
    let w = Window::around([100.3, 50.7], 20.0, (640, 480), 4).unwrap();
    assert_eq!((w.x % 4, w.y % 4), (0, 0));
    assert!(w.x as f64 <= 80.3 && (w.x + w.width) as f64 >= 120.3, "{w:?}");
    assert!(w.y as f64 <= 30.7 && (w.y + w.height) as f64 >= 70.7, "{w:?}");
    let edge = Window::around([5.0, 470.0], 20.0, (640, 480), 4).unwrap();
    assert_eq!((edge.x, edge.y + edge.height), (0, 480));
    assert_eq!(Window::around([-100.0, 10.0], 20.0, (640, 480), 4), None);
    assert_eq!(Window::around([f64::NAN, 10.0], 20.0, (640, 480), 4), None);
}

#[test]
fn renders_are_upright_sized_and_have_metric_depth() {
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    placement::set_up(&mut scene, 5, &PlacementConfig::default()).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    let cam = scene.ids.overhead;
    let (rgb, depth) = renderer.render(&scene.sim, cam, 320, 240, true).unwrap();
    assert_eq!(rgb.dimensions(), (320, 240));
    let depth = depth.unwrap();
    // Table top straight below the camera: 2.0 m away.
    let centre = depth.get_pixel(160, 120)[0] as f64;
    assert!((centre - 2.0).abs() < 0.01, "depth at centre {centre}");
    // Row 0 is the top: the ball at +y shows in the upper half.
    let camera = beerpong::brain::vision::PinholeCamera::from_model(&scene.sim, cam, 320, 240);
    for i in 0..2 {
        let p = scene.true_ball_position(i);
        let [u, v] = camera.project(&p).unwrap();
        let px = rgb.get_pixel(u as u32, v as u32);
        assert!(
            px[0] > 150 && px[1] > 120 && px[2] < 80,
            "ball {i} not yellow at ({u:.0},{v:.0}): {px:?}"
        );
        let d = depth.get_pixel(u as u32, v as u32)[0] as f64;
        // Depth runs along the optical axis, to the ball's near surface.
        let expected = -(camera.rotation.transpose() * (p - camera.position)).z - 0.025;
        assert!((d - expected).abs() < 0.01, "depth on ball {d} vs {expected}");
    }
    let err = renderer.render(&scene.sim, cam, 20000, 30, false).unwrap_err();
    assert!(
        matches!(
            err,
            Error::ImageSize {
                width: 20000,
                height: 30,
                max_width: 16384,
                max_height: 16384
            }
        ),
        "{err:?}"
    );
}

fn cli(args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_beerpong"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

/// A PNG rendered by `beerpong render` with `MUJOCO_GL=gl`: the image and the
/// GL description the CLI reports, or `Err(stderr)` if that back end cannot
/// make a context on this machine ("no OpenGL: ..."). Any other failure panics.
fn render_with(
    gl: &str,
    ball: &str,
    seed: u64,
    out: &std::path::Path,
) -> Result<(image::RgbImage, String), String> {
    let seed = seed.to_string();
    let o = cli(
        &[
            "render",
            "--seed",
            &seed,
            "--ball",
            ball,
            "--width",
            "640",
            "--height",
            "480",
            "--out",
            out.to_str().unwrap(),
        ],
        &[("MUJOCO_GL", gl)],
    );
    let stderr = String::from_utf8_lossy(&o.stderr).trim().to_owned();
    if !o.status.success() {
        assert!(stderr.contains("no OpenGL"), "{gl}: render failed: {stderr}");
        return Err(stderr);
    }
    let img = image::open(out).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (640, 480), "{gl}");
    let desc = stderr.rsplit(" with ").next().unwrap_or_default().to_owned();
    Ok((img, desc))
}

/// Back ends must agree on every ball's image centroid to this (0.3 px is
/// 0.9 mm on the table at 640 x 480). Measured with Mesa 22.3 (Debian 12),
/// EGL device "software" against OSMesa: the PNGs are bit-identical (32 of 32
/// renders: both balls, 320 x 240 and 640 x 480, seeds 0-7), a spread of
/// 0 px. Another rasteriser (a GPU's EGL device) may sample edges
/// differently, or lack multisampling: switching it off altogether
/// (offsamples 4 -> 0) moved centroids by at most 0.22 px (seed ball) and
/// 0.28 px (ping-pong) over seeds 0-19, which this admits. A back end off by
/// half a pixel or more fails.
const BACKEND_CENTROID_TOL_PX: f64 = 0.3;

#[test]
fn cli_renders_with_each_backend_and_rejects_bad_choices() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = DetectorConfig::default();
    let mut comparisons = 0;
    for (kind, ball, seed) in [(BallKind::Seed, "seed", 2), (BallKind::Pingpong, "pingpong", 11)] {
        // What the detector needs besides the image (calibration, table
        // height) and the ground truth, from the same seeded placement.
        let mut scene = Scene::load(kind).unwrap();
        placement::set_up(&mut scene, seed, &PlacementConfig::default()).unwrap();
        let camera =
            beerpong::brain::vision::PinholeCamera::from_model(&scene.sim, scene.ids.overhead, 640, 480);
        let table_z = table_top_z(&scene);
        let truth: Vec<Vector3<f64>> = (0..2).map(|i| scene.true_ball_position(i)).collect();
        let mut found = Vec::new();
        for gl in ["egl", "osmesa"] {
            let out = dir.path().join(format!("{ball}_{gl}.png"));
            let (img, desc) = match render_with(gl, ball, seed, &out) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("MUJOCO_GL={gl} is not available on this machine, not compared: {e}");
                    continue;
                }
            };
            let dets = detect_balls(&img, &camera, kind.radius(), table_z, &cfg);
            // Each back end on its own: both balls, where they are (the
            // detector's bound of the test above).
            assert_eq!(
                dets.balls.len(),
                2,
                "{gl} ({desc}), {ball} seed {seed}: {:?}",
                dets.balls
            );
            for t in &truth {
                let err = dets
                    .balls
                    .iter()
                    .map(|d| (Vector3::from(d.position) - t).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    err <= 1.5e-3,
                    "{gl} ({desc}), {ball}: ball at {t:?} found {:.3} mm off",
                    err * 1e3
                );
            }
            found.push((gl, desc, dets));
        }
        assert!(!found.is_empty(), "no GL back end rendered at all");
        // Same scene, every pair of back ends: the detector finds the same balls.
        for (i, (gl_a, desc_a, a)) in found.iter().enumerate() {
            for (gl_b, desc_b, b) in &found[i + 1..] {
                assert_eq!(a.balls.len(), b.balls.len(), "{gl_a} vs {gl_b}");
                for da in &a.balls {
                    let (px, mm) = b
                        .balls
                        .iter()
                        .map(|db| {
                            let [du, dv] = [
                                da.blob.centroid[0] - db.blob.centroid[0],
                                da.blob.centroid[1] - db.blob.centroid[1],
                            ];
                            (
                                du.hypot(dv),
                                (Vector3::from(da.position) - Vector3::from(db.position)).norm() * 1e3,
                            )
                        })
                        .min_by(|x, y| x.0.total_cmp(&y.0))
                        .unwrap();
                    assert!(
                        px <= BACKEND_CENTROID_TOL_PX,
                        "{ball} seed {seed}: {gl_a} ({desc_a}) and {gl_b} ({desc_b}) place a ball {px:.3} px ({mm:.3} mm) apart"
                    );
                    comparisons += 1;
                }
            }
        }
        if found.len() < 2 {
            eprintln!(
                "{ball} seed {seed}: only {} back end rendered; nothing to compare it with (checked against ground truth only)",
                found.len()
            );
        }
    }
    eprintln!("{comparisons} ball positions compared across GL back ends");
    let o = cli(
        &["render", "--out", dir.path().join("x.png").to_str().unwrap()],
        &[("MUJOCO_GL", "vulkan")],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("egl, osmesa"), "{err}");
    let o = cli(
        &[
            "render",
            "--camera",
            "nope",
            "--out",
            dir.path().join("x.png").to_str().unwrap(),
        ],
        &[],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("overhead") && err.contains("broadcast"),
        "{err}"
    );
    // EGL unusable: falls back to OSMesa by itself.
    let o = cli(
        &[
            "render",
            "--width",
            "64",
            "--height",
            "48",
            "--out",
            dir.path().join("y.png").to_str().unwrap(),
        ],
        &[("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent")],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn cli_detect_prints_the_documented_json() {
    let dir = tempfile::tempdir().unwrap();
    let ann = dir.path().join("ann.png");
    let o = cli(
        &[
            "detect",
            "--seed",
            "11",
            "--ball",
            "pingpong",
            "--json",
            "--annotate",
            ann.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["seed"], 11);
    assert_eq!(v["width"], 640);
    assert_eq!(v["height"], 480);
    assert_eq!(v["false_positives"], 0);
    let balls = v["balls"].as_array().unwrap();
    assert_eq!(balls.len(), 2);
    for b in balls {
        assert_eq!(b["true"].as_array().unwrap().len(), 3);
        assert_eq!(b["detected"].as_array().unwrap().len(), 3);
        assert!(b["error_mm"].as_f64().unwrap() < 1.5);
    }
    assert!(v["render_ms"].as_f64().unwrap() > 0.0 && v["detect_ms"].as_f64().unwrap() > 0.0);
    assert!(image::open(&ann).is_ok());
}

#[test]
fn a_ball_near_the_edge_of_a_narrow_table_is_found_when_the_table_is_known() {
    // The ball boy puts balls up to 3 cm from the long edges; on the
    // 0.61 m regulation table the outer ring of the occlusion check then
    // reaches the floor beyond the edge.
    use beerpong::layout::{Layout, Rack, Table};
    let layout = Layout::new(Table::Regulation, Rack::Ten);
    let mut scene = Scene::load_layout(BallKind::Seed, layout).unwrap();
    placement::set_up(&mut scene, 1, &PlacementConfig::default()).unwrap();
    let edge = Vector3::new(0.1744, 0.2646, 0.025);
    scene.place_ball(1, edge).unwrap();
    scene.place_ball(0, Vector3::new(0.35, -0.01, 0.025)).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    let frame = capture(&scene, &mut renderer, 640, 480);
    let z = table_top_z(&scene);
    let near_edge = |d: &beerpong::brain::vision::Detections| {
        d.balls
            .iter()
            .any(|b| (Vector3::from(b.position) - edge).norm() < 2e-3)
    };
    let unknown = perception::locate(&frame, BallKind::Seed, z, &DetectorConfig::default());
    assert!(!near_edge(&unknown), "{:?}", unknown.balls);
    let t = Table::Regulation.spec();
    let cfg = DetectorConfig {
        table_top: Some([t.near_end, t.far_end(), -0.5 * t.width, 0.5 * t.width]),
        ..DetectorConfig::default()
    };
    let known = perception::locate(&frame, BallKind::Seed, z, &cfg);
    assert!(near_edge(&known), "{:?} {:?}", known.balls, known.rejected);
    assert_eq!(known.balls.len(), 2);
}

/// The brain looks with the arm at its parking pose, or at the ready pose
/// it starts in (`knowledge::out_of_view`): the camera must see every spot
/// of the placement region whole (the nearest to the arm and the sides),
/// and nothing of the arm that looks like a ball (the marker in the hand),
/// on either table.
#[test]
fn the_parked_arm_hides_no_ball_and_shows_no_ball_colour() {
    use beerpong::brain::knowledge::{PARK_POSE, READY_POSE, out_of_view};
    use beerpong::layout::{Layout, Rack, Table};
    // The world starts its episodes where the brain believes it stands ready.
    assert_eq!(placement::HOME_POSE, READY_POSE);
    assert!(out_of_view(&READY_POSE) && out_of_view(&PARK_POSE));
    let region = PlacementConfig::default();
    for (table, pose) in [Table::Seed, Table::Regulation]
        .into_iter()
        .flat_map(|t| [(t, PARK_POSE), (t, READY_POSE)])
    {
        let mut scene = Scene::load_layout(BallKind::Seed, Layout::new(table, Rack::Ten)).unwrap();
        placement::set_up(&mut scene, 1, &region).unwrap();
        scene.set_arm_pose(&pose);
        let t = table.spec();
        let cfg = DetectorConfig {
            table_top: Some([t.near_end, t.far_end(), -0.5 * t.width, 0.5 * t.width]),
            ..DetectorConfig::default()
        };
        let mut renderer = Renderer::new(scene.sim.model()).unwrap();
        let mut look = |scene: &mut Scene, ball: Vector3<f64>| {
            scene.place_ball(0, ball).unwrap();
            scene.place_ball(1, Vector3::new(20.0, 0.0, 0.025)).unwrap();
            let frame = capture(scene, &mut renderer, 640, 480);
            perception::locate(&frame, BallKind::Seed, table_top_z(scene), &cfg).balls
        };
        let away = look(&mut scene, Vector3::new(20.0, 1.0, 0.025));
        assert!(
            away.is_empty(),
            "{table:?}: the arm at {pose:?} is seen as {away:?}"
        );
        let max_y = 0.5 * t.width - 0.03 - 0.025;
        let mut seen = 0;
        for r in [region.min_radius, region.max_radius] {
            for deg in [-65.0_f64, -40.0, -20.0, 0.0, 20.0, 40.0, 65.0] {
                let b = deg.to_radians();
                let spot = Vector3::new(r * b.cos(), r * b.sin(), 0.025);
                if spot.y.abs() > max_y {
                    continue;
                }
                let found = look(&mut scene, spot);
                assert_eq!(found.len(), 1, "{table:?}, {pose:?}, ball at {spot:?}: {found:?}");
                let err = (Vector3::from(found[0].position) - spot).norm();
                assert!(
                    err < 1.5e-3,
                    "{table:?}, {pose:?}, ball at {spot:?}: {:.2} mm off",
                    err * 1e3
                );
                seen += 1;
            }
        }
        assert!(seen >= 10, "{table:?}: only {seen} spots on the table");
    }
}
