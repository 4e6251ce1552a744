//! The command line refuses what it cannot do before doing any work: an
//! output it could not write, a value out of range. One line each, naming
//! the file or the value and what is wrong.

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs beerpong, killing it (and failing) if it takes longer than `limit`.
fn beerpong_within(args: &[&str], limit: Duration) -> (Output, Duration) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("beerpong {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    (child.wait_with_output().unwrap(), start.elapsed())
}

/// Fails within two seconds with one line of error naming `path`; returns it.
fn fails_fast_naming(args: &[&str], path: &str) -> String {
    let (out, took) = beerpong_within(args, Duration::from_secs(20));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(took < Duration::from_secs(2), "{args:?} took {took:?}: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one-line error: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(stderr.contains(path), "{args:?} does not name {path}: {stderr}");
    stderr
}

#[test]
fn play_with_a_video_in_a_missing_folder_fails_at_once_naming_it() {
    let err = fails_fast_naming(&["play", "--video", "/no/such/dir/x.mp4"], "/no/such/dir/x.mp4");
    assert!(err.contains("No such file or directory"), "{err}");
    assert!(!err.contains("Broken pipe"), "{err}");
}

#[test]
fn every_output_is_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    // A plain file where a folder should be: no folder can be made under it.
    let file = dir.path().join("file");
    std::fs::write(&file, "").unwrap();
    let under_file = |name: &str| file.join(name).to_str().unwrap().to_owned();
    let (frames, png) = (under_file("frames"), under_file("x.png"));
    let (frames, png) = (frames.as_str(), png.as_str());
    let missing = "/no/such/dir/out";
    let ok_png = dir.path().join("ok.png").to_str().unwrap().to_owned();
    for (args, path) in [
        (vec!["render", "--out", missing], missing),
        (vec!["render", "--out", &ok_png, "--depth", missing], missing),
        (vec!["detect", "--annotate", missing], missing),
        (vec!["pick", "--video", missing], missing),
        (vec!["play", "--plot", missing], missing),
        (vec!["play", "--trajectory", missing], missing),
        (vec!["play", "--frames", frames], frames),
        (vec!["play", "--video", png], png),
        (vec!["sweep", "--episodes", "2", "--out", missing], missing),
        (vec!["detect-eval", "--frames", frames], frames),
    ] {
        let err = fails_fast_naming(&args, path);
        assert!(err.contains("cannot write output"), "{err}");
    }
    assert!(!std::path::Path::new(&ok_png).exists(), "nothing written");
    assert!(!std::path::Path::new("/no").exists());
}

#[test]
fn negative_seeds_and_missing_cups_say_what_is_wrong() {
    for (args, says) in [
        (
            vec!["play", "--seed", "-1"],
            "seed must be a non-negative integer, got -1",
        ),
        (vec!["render", "--seed", "-5", "--out", "x.png"], "got -5"),
        (vec!["sweep", "--episodes", "2", "--seed-base", "-1"], "got -1"),
        (
            vec!["pick-eval", "--seed-base", "x"],
            "seed must be a non-negative integer, got x",
        ),
        (
            vec!["play", "--target", "6"],
            "cup 6 does not exist: cups are 0..5",
        ),
        (vec!["play", "--target", "-1"], "got -1"),
        (
            vec!["play", "--target", "banana"],
            "(words not understood: banana); the cups are named \"front\", \"middle right\"",
        ),
        (
            vec!["play", "--rack", "ten", "--target", "cup 10"],
            "cup 10 does not exist",
        ),
        (
            vec!["play", "--call", "front", "--call", "back left"],
            "one throw takes one call, got 2",
        ),
        (
            vec!["play", "--target", "front", "--call", "back left"],
            "cannot be used with",
        ),
        (
            vec!["game", "--call", "hit the back"],
            "words not understood: back",
        ),
        (
            vec!["game", "--call", "front or back left"],
            "calls more than one cup: [0, 5]",
        ),
        (
            vec!["sweep", "--episodes", "2", "--shard", "3/2"],
            "shard = 3/2 is invalid: need I/N with 1 <= I <= N",
        ),
        (vec!["detect", "--width", "0"], "--width"),
        (vec!["game", "--rerack", "0"], "a whole number from 1, got `0`"),
        (vec!["game", "--rerack", "abc"], "got `abc`"),
        (
            vec!["game", "--rerack", "6,3"],
            "cannot re-rack at 6 cups left: the rack has 6 cups",
        ),
        (
            vec!["game", "--rerack", "3,3"],
            "at 3 cups left: the count is given twice",
        ),
        (
            vec!["game", "--rack", "ten", "--rerack", "6,5"],
            "at 5 cups left: the rules have formations for 1, 2, 3, 4, 6 cups",
        ),
        (vec!["sweep", "--games", "2", "--rerack", "7"], "at 7 cups left"),
        (vec!["sweep", "--episodes", "2", "--rerack", "3"], "needs --games"),
        (vec!["sweep", "--episodes", "2", "--max-throws", "3"], "--games"),
    ] {
        let (out, _) = beerpong_within(&args, Duration::from_secs(20));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

#[test]
fn summarize_names_the_file_and_line_that_is_not_an_episode() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.jsonl");
    std::fs::write(&path, "\n{\"index\": 0}\n").unwrap();
    let err = fails_fast_naming(&["summarize", path.to_str().unwrap()], "bad.jsonl");
    assert!(err.contains("bad.jsonl:2: not an episode line"), "{err}");
}
