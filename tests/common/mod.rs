//! Helpers shared by the integration tests.

// Each test crate includes this module and uses only some of it.
#![allow(dead_code)]

use beerpong::harness::play::PlayReport;
use std::path::{Path, PathBuf};

/// Asserts that two episodes missed by the same distance, to the bit.
pub fn assert_same_miss(a: &PlayReport, b: &PlayReport) {
    assert_eq!(
        a.miss_m.to_bits(),
        b.miss_m.to_bits(),
        "{} against {}",
        a.miss_m,
        b.miss_m
    );
}

/// Asserts that two episodes' balls flew the same flight: every recorded
/// time and position, to the bit.
pub fn assert_same_flight(a: &PlayReport, b: &PlayReport) {
    assert_eq!(a.trajectory.len(), b.trajectory.len());
    for (x, y) in a.trajectory.iter().zip(&b.trajectory) {
        assert_eq!(x.t.to_bits(), y.t.to_bits());
        assert_eq!(x.pos.map(f64::to_bits), y.pos.map(f64::to_bits), "at t = {}", x.t);
    }
}

/// The source tree's `mjcf/` (what the binary carries built in).
pub fn source_mjcf() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf")
}

/// ffprobe's JSON for the first video stream of a file, with its frames
/// counted (`entries`: the `-show_entries stream=` list).
pub fn probe_video(path: &Path, entries: &str) -> serde_json::Value {
    let probe = std::process::Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-count_frames",
            "-show_entries",
        ])
        .arg(format!("stream={entries}"))
        .args(["-of", "json"])
        .arg(path)
        .output()
        .expect("ffprobe not found: apt-get install ffmpeg (.ci/setup)");
    assert!(
        probe.status.success(),
        "{}",
        String::from_utf8_lossy(&probe.stderr)
    );
    serde_json::from_slice(&probe.stdout).unwrap()
}

/// Writes a copy of the stock MJCF directory into `dir` with one file
/// edited: a world changed in its files only, the brain's files untouched.
pub fn world_with(dir: &Path, file: &str, edit: impl Fn(&str) -> String) {
    for entry in std::fs::read_dir(source_mjcf()).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let text = if name == file { edit(&text) } else { text };
        std::fs::write(dir.join(name), text).unwrap();
    }
}

/// A copy of the stock MJCF in `dir` whose overhead camera sits 5 mm off in
/// x, 4 mm in y, 5 mm low, turned 0.2 deg about its axis and tilted 0.3 deg
/// (8.1 mm and 0.36 deg from the nominal mount the brain knows).
pub fn world_with_moved_camera(dir: &Path) {
    world_with(dir, "cameras.xml", |t| {
        let stock = r#"<camera name="overhead" pos="0.815 0 2.0" xyaxes="1 0 0 0 1 0" fovy="40"/>"#;
        assert!(t.contains(stock));
        t.replace(
            stock,
            r#"<camera name="overhead" pos="0.820 0.004 1.995" xyaxes="0.99999391 0.00349065 0 -0.00349060 0.99998021 0.00523596" fovy="40"/>"#,
        )
    });
}
