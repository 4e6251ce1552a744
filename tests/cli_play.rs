//! The episode commands as a user runs them.

mod common;
use std::path::Path;
use std::process::Command;

fn beerpong(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn play_writes_json_trajectory_plot_video_and_frames() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_owned();
    let out = beerpong(&[
        "play",
        "--seed",
        "9",
        "--target",
        "2",
        "--json",
        "--trajectory",
        &p("t.csv"),
        "--plot",
        &p("plot.png"),
        "--video",
        &p("v.mp4"),
        "--frames",
        &p("frames"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "seed",
        "target",
        "ball",
        "planner",
        "hit",
        "landed_cup",
        "miss_m",
        "release",
        "peak_joint_speed_frac",
        "sim_time_s",
        "wall_time_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["target"], 2);
    assert_eq!(v["planner"], "model");
    assert_eq!(v["hit"], true);
    assert_eq!(v["landed_cup"], 2, "a hit rests in the target cup");
    for key in ["t", "pos", "vel"] {
        assert!(v["release"].get(key).is_some());
    }
    let csv = std::fs::read_to_string(p("t.csv")).unwrap();
    assert!(csv.starts_with("t,x,y,z,vx,vy,vz"));
    assert!(csv.lines().count() > 300);
    assert!(image::open(p("plot.png")).is_ok());
    let mp4 = std::fs::read(p("v.mp4")).unwrap();
    assert_eq!(&mp4[4..8], b"ftyp");
    let frames = std::fs::read_dir(p("frames")).unwrap().count();
    // 30 frames per simulated second.
    let expected = (v["sim_time_s"].as_f64().unwrap() * 30.0) as usize;
    assert!(frames.abs_diff(expected) <= 2, "{frames} frames for {expected}");
    // The video holds the same frames, at 30 fps (ffprobe: package ffmpeg).
    let probe = common::probe_video(Path::new(&p("v.mp4")), "nb_read_frames,r_frame_rate");
    let stream = &probe["streams"][0];
    assert_eq!(stream["r_frame_rate"], "30/1", "{probe}");
    assert_eq!(stream["nb_read_frames"], frames.to_string(), "{probe}");
}

/// The episode lines of a sweep's `--out` file.
fn episode_lines(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Checks a summary against the episode lines it claims to summarise,
/// recomputed here: counts overall and per cup, other-cup landings,
/// failures, and the means of the per-episode figures.
fn check_summary(s: &serde_json::Value, lines: &[serde_json::Value]) {
    let n = lines.len();
    let ok: Vec<&serde_json::Value> = lines.iter().filter(|l| l["error"].is_null()).collect();
    let hit = |l: &serde_json::Value| l["hit"] == true;
    let hits = ok.iter().filter(|l| hit(l)).count();
    assert_eq!(s["episodes"], n, "{s}");
    assert_eq!(s["hits"], hits, "{s}");
    assert_eq!(s["failed"], n - ok.len(), "{s}");
    assert!((s["hit_rate"].as_f64().unwrap() - hits as f64 / n as f64).abs() < 1e-12);
    let per_cup = s["per_cup"].as_array().unwrap();
    assert_eq!(per_cup.len(), beerpong::plant::SEED_RACK_CUPS);
    for (c, entry) in per_cup.iter().enumerate() {
        let aimed = lines.iter().filter(|l| l["target"] == c).count();
        let scored = ok.iter().filter(|l| l["target"] == c && hit(l)).count();
        assert_eq!(entry, &serde_json::json!([aimed, scored]), "cup {c}: {s}");
    }
    let other = ok
        .iter()
        .filter(|l| !hit(l) && !l["landed_cup"].is_null())
        .count();
    assert_eq!(s["other_cup"], other, "{s}");
    let mean = |key: &str| {
        let v: Vec<f64> = ok.iter().map(|l| l[key].as_f64().unwrap()).collect();
        (
            v.iter().sum::<f64>() / v.len() as f64,
            v.iter().cloned().fold(0.0, f64::max),
        )
    };
    let close = |a: &serde_json::Value, b: f64| (a.as_f64().unwrap() - b).abs() <= 1e-12 * b.abs().max(1.0);
    let (miss_mean, miss_worst) = mean("miss_m");
    assert!(close(&s["mean_miss_m"], miss_mean), "{s}");
    assert!(close(&s["worst_miss_m"], miss_worst), "{s}");
    assert!(close(&s["mean_wall_time_s"], mean("wall_time_s").0), "{s}");
    assert!(close(&s["mean_step_share"], mean("step_share").0), "{s}");
}

#[test]
fn sweep_shards_merge_into_one_summary() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.jsonl");
    let b = dir.path().join("b.jsonl");
    let mut all = Vec::new();
    for (shard, file, indices) in [("1/2", &a, [0, 2]), ("2/2", &b, [1, 3])] {
        let out = beerpong(&[
            "sweep",
            "--episodes",
            "4",
            "--jobs",
            "2",
            "--seed-base",
            "42",
            "--shard",
            shard,
            "--out",
            file.to_str().unwrap(),
            "--json",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let lines = episode_lines(file);
        // Shard I of 2 runs the episodes with index = I - 1 (mod 2), each
        // with the seed and cup the sweep assigns to that index.
        let mut got: Vec<u64> = lines.iter().map(|l| l["index"].as_u64().unwrap()).collect();
        got.sort();
        assert_eq!(got, indices, "{shard}");
        for l in &lines {
            let (seed, target) =
                beerpong::harness::sweep::episode_seed(42, l["index"].as_u64().unwrap() as usize, 6);
            assert_eq!(
                (l["seed"].as_u64(), l["target"].as_u64()),
                (Some(seed), Some(target as u64))
            );
            assert_eq!(l["ball"], "seed");
            assert_eq!(l["planner"], "model");
            assert_eq!(
                (l["table"].as_str(), l["rack"].as_str()),
                (Some("seed"), Some("six"))
            );
        }
        check_summary(&s, &lines);
        all.extend(lines);
    }
    // Each episode line is consistent in itself.
    let reach = 0.04 + beerpong::plant::BallKind::Seed.radius();
    for l in &all {
        if !l["error"].is_null() {
            assert!(
                l["hit"].is_null() && l["landed_cup"].is_null() && l["miss_m"].is_null(),
                "{l}"
            );
            continue;
        }
        let target = l["target"].as_u64().unwrap();
        let landed = l["landed_cup"].as_u64();
        let miss = l["miss_m"].as_f64().unwrap();
        // A hit is a ball resting in the cup aimed at, nothing else.
        assert_eq!(l["hit"].as_bool().unwrap(), landed == Some(target), "{l}");
        assert!(miss.is_finite() && miss >= 0.0, "{l}");
        if landed == Some(target) {
            // Crossing the rims' height farther than rim radius (0.04 m) +
            // ball radius from the cup's axis, the ball misses its rim.
            assert!(miss < reach, "hit, yet {miss} m from the cup's centre: {l}");
        }
        assert!(l["sim_time_s"].as_f64().unwrap() > 0.0 && l["wall_time_s"].as_f64().unwrap() > 0.0);
        let share = l["step_share"].as_f64().unwrap();
        assert!(share > 0.0 && share <= 1.0, "{l}");
        // The world's own stepping is part of the episode's wall time.
        let world = l["world_step_s"].as_f64().unwrap();
        assert!(world > 0.0 && world < l["wall_time_s"].as_f64().unwrap(), "{l}");
        // So are the camera's images (the look and the calibration's),
        // which are not the world's stepping.
        let imaging = l["imaging_s"].as_f64().unwrap();
        assert!(
            imaging > 0.0 && world + imaging < l["wall_time_s"].as_f64().unwrap(),
            "{l}"
        );
    }
    let out = beerpong(&["summarize", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    check_summary(&s, &all);
    assert!(s["mean_step_share"].as_f64().unwrap() > 0.0);
    let out = beerpong(&["sweep", "--episodes", "4", "--shard", "3/2"]);
    assert!(!out.status.success());
    let out = beerpong(&["summarize", "/no/such.jsonl"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).starts_with("error:"));
}
