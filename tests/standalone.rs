//! The binary stands on its own: it carries the scene (`plant::mjcf`), plays
//! with the source tree out of sight, and still loads an edited tree from
//! `--mjcf-dir`, naming a broken file with MuJoCo's message.

mod common;
use beerpong::Error;
use beerpong::layout::{Layout, Rack, Table};
use beerpong::mujoco::Model;
use beerpong::plant::equipment::{self, Side};
use beerpong::plant::mjcf::{self, MjcfSource};
use beerpong::plant::{BallKind, world_model};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn beerpong(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(args)
        .env_remove(mjcf::DIR_VAR)
        .output()
        .unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `export-mjcf` into a fresh directory.
fn exported() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = beerpong(&["export-mjcf", dir.path().to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    dir
}

fn files_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_owned();
            (name, std::fs::read(&path).unwrap())
        })
        .collect();
    files.sort();
    files
}

/// What a model is, as far as the program can tell: its sizes and its
/// reference configuration, bit for bit.
fn assert_same_model(a: &Model, b: &Model, what: &str) {
    assert!(a.same_layout(b), "{what}: sizes differ");
    let bits = |m: &Model| m.qpos0().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a), bits(b), "{what}: qpos0 differs");
    let offsets = |m: &Model| m.geoms().map(|g| m.geom_offset(g)).collect::<Vec<_>>();
    assert_eq!(offsets(a), offsets(b), "{what}: geom positions differ");
}

#[test]
fn export_mjcf_writes_the_source_tree_byte_for_byte() {
    let dir = exported();
    let (written, source) = (files_of(dir.path()), files_of(&common::source_mjcf()));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&written), names(&source));
    for ((name, a), (_, b)) in written.iter().zip(&source) {
        assert!(a == b, "{name} differs from mjcf/{name}");
    }
}

#[test]
fn the_built_in_tree_loads_to_the_models_of_the_files_on_disk() {
    let dir = exported();
    let on_disk = MjcfSource::Dir(dir.path().to_path_buf());
    for ball in [BallKind::Seed, BallKind::Pingpong] {
        // The stock scene as MuJoCo's own loader (and mujoco-simulate)
        // opens it from the exported files.
        let file = dir.path().join(ball.scene_file());
        let simulate = Model::from_xml(&file).unwrap();
        let built_in = equipment::load(&MjcfSource::Embedded, ball, Layout::default(), Side::World).unwrap();
        assert_same_model(&built_in, &simulate, ball.scene_file());
        for side in [Side::World, Side::Brain] {
            for layout in [Layout::default(), Layout::new(Table::Regulation, Rack::Ten)] {
                let what = equipment::root_file(ball, layout, side);
                let a = equipment::load(&MjcfSource::Embedded, ball, layout, side).unwrap();
                let b = equipment::load(&on_disk, ball, layout, side).unwrap();
                assert_same_model(&a, &b, &what);
            }
        }
    }
}

/// `unshare` arguments under which the source tree can be hidden under an
/// empty tmpfs (root, or unprivileged user namespaces), if any.
fn hiding(source: &Path) -> Option<&'static [&'static str]> {
    let probe = r#"mount -t tmpfs none "$1" && test ! -e "$1/mjcf""#;
    [&["--mount"][..], &["--map-root-user", "--mount"]]
        .into_iter()
        .find(|args| {
            Command::new("unshare")
                .args(*args)
                .args(["sh", "-c", probe, "sh"])
                .arg(source)
                .output()
                .is_ok_and(|out| out.status.success())
        })
}

/// Runs `beerpong args` from a copy of the binary in an empty folder,
/// with `CARGO_MANIFEST_DIR` pointing nowhere and, where [`hiding`] finds a
/// way, the source tree hidden. Returns the output and whether the tree was
/// hidden.
fn run_copied(args: &[&str]) -> (Output, bool) {
    let work = tempfile::tempdir().unwrap();
    let bin = work.path().join("beerpong");
    std::fs::copy(env!("CARGO_BIN_EXE_beerpong"), &bin).unwrap();
    let empty = work.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR"));
    let hide = hiding(source);
    let mut cmd = match hide {
        Some(unshare_args) => {
            let script = r#"mount -t tmpfs none "$1" && shift && exec "$@""#;
            let mut cmd = Command::new("unshare");
            cmd.args(unshare_args)
                .args(["sh", "-c", script, "sh"])
                .arg(source)
                .arg(&bin);
            cmd
        }
        None => Command::new(&bin),
    };
    let out = cmd
        .args(args)
        .current_dir(&empty)
        .env("CARGO_MANIFEST_DIR", "/nonexistent")
        .env_remove(mjcf::DIR_VAR)
        .output()
        .unwrap();
    (out, hide.is_some())
}

#[test]
fn a_copied_binary_plays_an_episode_with_the_source_tree_out_of_sight() {
    let (out, hidden) = run_copied(&["play", "--seed", "3", "--target", "1", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    if !hidden {
        eprintln!("no mount namespace here: played with the source tree in sight");
    }
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["target"], 1);
    assert!(report["hit"].is_boolean(), "{report}");
    assert!(report["sim_time_s"].as_f64().unwrap() > 1.0, "{report}");
}

#[test]
fn no_source_file_names_the_build_machines_paths() {
    // `env!("CARGO_MANIFEST_DIR")` and the like are for tests and benches:
    // in the library or the binary they would tie it to the build folder.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![src];
    let mut files = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files += 1;
                let text = std::fs::read_to_string(&path).unwrap();
                for bad in ["CARGO_MANIFEST_DIR", "option_env!", "file!()"] {
                    assert!(!text.contains(bad), "{} names {bad}", path.display());
                }
            }
        }
    }
    assert!(files > 20, "{files}");
}

/// An exported tree in which `file`'s first `from` reads `to`.
fn edited(file: &str, from: &str, to: &str) -> tempfile::TempDir {
    let dir = exported();
    let path = dir.path().join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(from), "{file} has no {from}");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    dir
}

#[test]
fn mjcf_dir_loads_the_edited_tree_and_wins_over_the_environment() {
    let dir = edited("common.xml", "timestep=\"0.001\"", "timestep=\"0.0005\"");
    let d = dir.path().to_str().unwrap();
    let info = |args: &[&str], env: Option<&str>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_beerpong"));
        cmd.args(args).env_remove(mjcf::DIR_VAR);
        if let Some(e) = env {
            cmd.env(mjcf::DIR_VAR, e);
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        String::from_utf8(out.stdout).unwrap()
    };
    let stock = exported();
    let s = stock.path().to_str().unwrap();
    assert!(info(&["info"], None).contains("timestep   0.001 s"));
    assert!(info(&["info", "--mjcf-dir", d], None).contains("timestep   0.0005 s"));
    assert!(info(&["info"], Some(d)).contains("timestep   0.0005 s"));
    assert!(info(&["--mjcf-dir", s, "info"], Some(d)).contains("timestep   0.001 s"));
}

#[test]
fn a_broken_file_in_mjcf_dir_gives_mujocos_message_with_its_name() {
    let dir = edited("cups.xml", "<geom ", "<geom <");
    let out = beerpong(&["play", "--seed", "1", "--mjcf-dir", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains(&format!("{}", dir.path().join("cups.xml").display())),
        "{text}"
    );
    assert!(text.contains("XML parse error"), "{text}");

    // The same in the library's terms; a file included by an included one
    // (robot.xml's hand.xml) is found too.
    for (file, outer) in [("cups.xml", "scene.xml"), ("hand.xml", "brain_seed.xml")] {
        let dir = edited(file, "<geom ", "<geom <");
        let source = MjcfSource::Dir(dir.path().to_path_buf());
        let side = if outer == "scene.xml" {
            Side::World
        } else {
            Side::Brain
        };
        let err = equipment::load(&source, BallKind::Seed, Layout::default(), side).unwrap_err();
        let want = (dir.path().join(outer), dir.path().join(file));
        assert!(
            matches!(&err, Error::BrokenInclude { root, file, message }
                if (root.clone(), file.clone()) == want && message.contains("XML parse error")),
            "{err:?}"
        );
    }
}

#[test]
fn a_broken_root_or_a_schema_error_is_a_load_error_naming_the_root() {
    for (file, from, to) in [
        ("scene.xml", "<include ", "<include <"),
        ("cups.xml", "<geom ", "<geom bogus=\"1\" "),
    ] {
        let dir = edited(file, from, to);
        let source = MjcfSource::Dir(dir.path().to_path_buf());
        let err = equipment::load(&source, BallKind::Seed, Layout::default(), Side::World).unwrap_err();
        let root: PathBuf = dir.path().join("scene.xml");
        assert!(
            matches!(&err, Error::Load { path, message } if path == &root && !message.is_empty()),
            "{file}: {err:?}"
        );
    }
    // The stock tree, for contrast, loads.
    world_model(BallKind::Seed, Layout::default()).unwrap();
}
