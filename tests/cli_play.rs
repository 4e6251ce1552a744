//! The episode commands as a user runs them.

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
}

#[test]
fn sweep_shards_merge_into_one_summary() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.jsonl");
    let b = dir.path().join("b.jsonl");
    for (shard, file) in [("1/2", &a), ("2/2", &b)] {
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
        assert_eq!(s["episodes"], 2);
    }
    let out = beerpong(&["summarize", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(s["episodes"], 4);
    assert_eq!(s["hits"], 4);
    assert!(s["mean_step_share"].as_f64().unwrap() > 0.0);
    let out = beerpong(&["sweep", "--episodes", "4", "--shard", "3/2"]);
    assert!(!out.status.success());
    let out = beerpong(&["summarize", "/no/such.jsonl"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).starts_with("error:"));
}
