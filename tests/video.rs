//! The game video (`beerpong game --video`): its tracking broadcast camera
//! keeps the ball in frame and clear of the caption, from the wind-up to
//! where the ball comes to rest, on either table; the frames show it where
//! the camera model says; the MP4 holds every frame.

use beerpong::brain::player;
use beerpong::brain::reach::needed_speed;
use beerpong::brain::throw::Planner;
use beerpong::harness::game;
use beerpong::harness::overlay::PixelBox;
use beerpong::harness::video::Recorder;
use beerpong::io::Command;
use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::{BallKind, NUM_BALLS, Scene};
use beerpong::world::World;
use image::RgbImage;
use nalgebra::Vector3;
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

mod common;

/// Where one frame showed one ball in play (ground truth).
#[derive(Debug, Clone, Copy)]
struct Sighting {
    frame: usize,
    size: (u32, u32),
    ball: usize,
    held: bool,
    pos: Vector3<f64>,
    /// Continuous image coordinates (NaN: behind the camera).
    uv: [f64; 2],
    /// A ball-coloured pixel lies within 3 px of `uv`.
    drawn: bool,
    /// Where the frame's caption is.
    caption: Option<PixelBox>,
}

type Log = Rc<RefCell<Vec<Sighting>>>;

/// Frames big enough to see the ball in (2–3 px radius), and smaller
/// ones, quicker to render, where only the camera's pose matters.
const SEEING: (u32, u32) = (320, 240);
const SMALL: (u32, u32) = (160, 120);
/// The game's frame rate: half the CLI's, as a frame costs its rendering
/// (30 ms on llvmpipe, whatever the size).
const FPS: u32 = 15;

impl Sighting {
    /// The ball lies 1 % in from the frame's edges, clear of the caption.
    fn in_safe_part(&self) -> bool {
        let (w, h) = (self.size.0 as f64, self.size.1 as f64);
        let [u, v] = self.uv;
        (0.01 * w..=0.99 * w).contains(&u)
            && (0.01 * h..=0.99 * h).contains(&v)
            && !self.caption.is_some_and(|b| covers(&b, self.uv))
    }
}

/// `b` or the 3 px around it covers `[u, v]`.
fn covers(b: &PixelBox, [u, v]: [f64; 2]) -> bool {
    let (x0, y0) = (b.x as f64 - 3.0, b.y as f64 - 3.0);
    (x0..=x0 + b.width as f64 + 6.0).contains(&u) && (y0..=y0 + b.height as f64 + 6.0).contains(&v)
}

/// The ball's yellow (rgba 1 0.82 0.05), however lit.
fn ball_coloured(p: &image::Rgb<u8>) -> bool {
    let [r, g, b] = p.0.map(f64::from);
    r > 90.0 && g > 0.6 * r && g < 0.98 * r && b < 0.4 * r
}

fn drawn_at(frame: &RgbImage, [u, v]: [f64; 2]) -> bool {
    let (cu, cv) = (u.floor() as i64, v.floor() as i64);
    (-3..=3).any(|dv| {
        (-3..=3).any(|du| {
            let (x, y) = (cu + du, cv + dv);
            x >= 0
                && y >= 0
                && (x as u32) < frame.width()
                && (y as u32) < frame.height()
                && ball_coloured(frame.get_pixel(x as u32, y as u32))
        })
    })
}

/// A tracking broadcast recorder (into `video`, if given) whose hook logs
/// where each frame shows each ball in play (not taken away under the
/// floor with its cup).
fn logging_recorder(scene: &Scene, size: (u32, u32), fps: u32, video: Option<&Path>) -> (Recorder, Log) {
    let rec = Recorder::new(scene, scene.ids.broadcast, size, fps, video, None).unwrap();
    let mut rec = rec.tracking(scene).unwrap();
    let log: Log = Rc::default();
    let sink = log.clone();
    let mut frame = 0;
    rec.on_frame(Box::new(move |f| {
        let (scene, image) = (f.scene, f.image);
        let held = scene.held_ball();
        for ball in 0..NUM_BALLS {
            let pos = scene.true_ball_position(ball);
            if pos.z < -1.0 {
                continue;
            }
            let uv = f.camera.project(&pos).unwrap_or([f64::NAN; 2]);
            let (held, drawn) = (held == Some(ball), drawn_at(image, uv));
            sink.borrow_mut().push(Sighting {
                frame,
                size,
                ball,
                held,
                pos,
                uv,
                drawn,
                caption: f.caption,
            });
        }
        frame += 1;
    }));
    (rec, log)
}

fn report(bad: &[&Sighting]) -> String {
    bad.iter().take(8).map(|s| format!("{s:?}\n")).collect()
}

/// Flings ball 0 from the robot's release point (the recorded seed-ball
/// throw at cup 3, tests/data/seed_s102_cup3.csv) at `elevation_deg`,
/// `factor` times the speed the flight model needs to come down at `to`,
/// with the camera following it as the referee has it do, for 2.5 s or
/// until it falls off the table (where the referee gives it back).
fn fling(table: Table, ball: BallKind, to: Vector3<f64>, elevation_deg: f64, factor: f64) -> Vec<Sighting> {
    let mut scene = Scene::load_layout(ball, Layout::new(table, Rack::Ten)).unwrap();
    let from = Vector3::new(-0.208, 0.136, 0.723);
    let elevation = elevation_deg.to_radians();
    let speed = factor * needed_speed(&scene.flight_model(), &from, &to, elevation);
    let heading = (to - from).xy().normalize() * elevation.cos();
    scene.place_ball(0, from).unwrap();
    scene.set_ball_velocity(0, Vector3::new(heading.x, heading.y, elevation.sin()) * speed);
    let (mut rec, log) = logging_recorder(&scene, SEEING, 30, None);
    rec.set_caption(vec![
        "throw 1".into(),
        "6 cups left".into(),
        "throw 1 \u{2014} in cup 0".into(),
    ]);
    let hold = Command::hold([0.0; 3]);
    while scene.sim.time() < 2.5 && scene.true_ball_position(0).z > game::FALLEN_Z {
        scene.step_under(&hold).unwrap();
        rec.follow(Some(scene.true_ball_position(0)));
        rec.capture(&scene).unwrap();
    }
    let seen = log.take();
    seen.into_iter().filter(|s| s.ball == 0).collect()
}

/// Lobs, long balls and a ping-pong ball bouncing off the back row (one
/// flies 1.7 m past the far end): the camera keeps each in frame, and the
/// frames show it where the camera model projects it while it flies.
#[test]
fn a_flung_ball_stays_in_frame_on_either_table() {
    for table in [Table::Seed, Table::Regulation] {
        let corner = Vector3::new(table.spec().far_end() - 0.1, 0.2, table.cup().height);
        for (ball, elevation, factor) in [
            (BallKind::Seed, 26.5, 1.0),
            (BallKind::Seed, 26.5, 1.15),
            (BallKind::Pingpong, 26.5, 1.0),
            (BallKind::Seed, 40.0, 1.0),
        ] {
            let case = format!("{table:?} table, {ball:?} ball, {elevation}° x{factor}");
            let seen = fling(table, ball, corner, elevation, factor);
            let out: Vec<&Sighting> = seen.iter().filter(|s| !s.in_safe_part()).collect();
            assert!(out.is_empty(), "{case}: out of frame\n{}", report(&out));
            let flying: Vec<&Sighting> = seen.iter().filter(|s| s.pos.z > 0.2).collect();
            let hidden: Vec<&Sighting> = flying.iter().copied().filter(|s| !s.drawn).collect();
            eprintln!(
                "{case}: {} frames, {} in the air, {} not drawn",
                seen.len(),
                flying.len(),
                hidden.len()
            );
            assert!(
                flying.len() > 10 && hidden.len() * 10 <= flying.len(),
                "{case}: not drawn\n{}",
                report(&hidden)
            );
        }
    }
}

/// A two-throw game on the seed table, recorded: in every frame the ball
/// in the hand and a ball in flight or rolling are in frame, and the MP4
/// holds every frame, one per 1/15 s simulated. (The regulation rack is
/// out of the swing's reach: a game there throws nothing; the flings above
/// cover its flights.)
#[test]
fn a_game_video_keeps_the_ball_in_frame_and_holds_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let video = dir.path().join("game.mp4");
    let layout = Layout::new(Table::Seed, Rack::Six);
    let mut world = World::new(Scene::load_layout(BallKind::Seed, layout).unwrap())
        .with_camera()
        .unwrap();
    let mut brain = player(BallKind::Seed, layout, Planner::Model).unwrap();
    let (rec, log) = logging_recorder(world.truth(), SMALL, FPS, Some(&video));
    let none = beerpong::world::rerack::Reracks::default();
    let r = game::game(&mut world, brain.as_mut(), Planner::Model, 1, 2, &none, Some(rec)).unwrap();
    eprintln!("{}", r.to_text());
    assert_eq!(r.throws, 2);
    let seen = log.take();
    let frames = seen.last().unwrap().frame + 1;
    // A ball moving between frames (a ball-boy return jumps, and is not).
    let moving = |s: &Sighting| {
        let before = seen.iter().find(|b| b.ball == s.ball && b.frame + 1 == s.frame);
        let d = before.map_or(0.0, |b| (s.pos - b.pos).norm());
        d * FPS as f64 > 0.05 && d < 0.6
    };
    let watched: Vec<&Sighting> = seen.iter().filter(|s| s.held || moving(s)).collect();
    let thrown = watched.iter().filter(|s| !s.held && s.pos.z > 0.3).count();
    eprintln!(
        "{frames} frames, {} with a held or moving ball, {thrown} in flight",
        watched.len()
    );
    assert!(thrown >= 10, "{thrown} frames of a ball in flight");
    let out: Vec<&Sighting> = watched.iter().copied().filter(|s| !s.in_safe_part()).collect();
    assert!(out.is_empty(), "out of frame\n{}", report(&out));
    assert!(seen.iter().all(|s| s.caption.is_some()), "every frame captioned");
    let expected = (r.sim_time_s * FPS as f64).round() as usize;
    assert!(frames.abs_diff(expected) <= 2, "{frames} frames for {expected}");
    let probe = common::probe_video(&video, "nb_read_frames,width,height");
    let stream = &probe["streams"][0];
    assert_eq!(stream["nb_read_frames"], frames.to_string(), "{probe}");
    assert_eq!(
        (stream["width"].as_u64(), stream["height"].as_u64()),
        (Some(160), Some(120))
    );
}
