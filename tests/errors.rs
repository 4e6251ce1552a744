//! Bad input gives a clear error carrying MuJoCo's text, never a crash or a hang.

use beerpong::Error;
use beerpong::mujoco::{BodyId, Model, Simulation};
use beerpong::plant::BallKind;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn write_xml(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    path
}

#[test]
fn missing_file_is_a_load_error_naming_the_path() {
    let err = Model::from_xml("/nonexistent/scene.xml").unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, Error::Load { .. }), "{err:?}");
    assert!(text.contains("/nonexistent/scene.xml"), "{text}");
}

#[test]
fn malformed_xml_carries_mujocos_message() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_xml(dir.path(), "bad.xml", "<mujoco><worldbody><body></mujoco>");
    let err = Model::from_xml(&path).unwrap_err();
    let Error::Load { message, .. } = &err else {
        panic!("{err:?}")
    };
    // MuJoCo (tinyxml) reports the XML error; the text is MuJoCo's own.
    assert!(message.to_lowercase().contains("xml"), "{message}");
    assert!(err.to_string().contains("bad.xml"));
}

#[test]
fn unknown_body_in_valid_xml_carries_mujocos_message() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_xml(
        dir.path(),
        "unknown.xml",
        r#"<mujoco><worldbody><body name="a"><freejoint/><geom size="0.1"/></body></worldbody>
           <equality><weld body1="a" body2="no_such_body"/></equality></mujoco>"#,
    );
    let err = Model::from_xml(&path).unwrap_err();
    let Error::Load { message, .. } = &err else {
        panic!("{err:?}")
    };
    assert!(message.contains("no_such_body"), "{message}");
}

#[test]
fn unknown_names_are_errors_naming_kind_and_name() {
    let model = beerpong::plant::world_model(BallKind::Seed, Default::default()).unwrap();
    let err = model.body("ghost").unwrap_err();
    assert_eq!(err.to_string(), "no body named `ghost` in the model");
    let err = model.camera("nope").unwrap_err();
    assert!(err.to_string().contains("camera"));
    assert!(model.id::<BodyId>("ball0").is_ok());
}

#[test]
fn a_fatal_mujoco_error_returns_err_and_the_simulation_recovers() {
    // A stack big enough to compile and step four spheres apart, but too small
    // once they overlap: mj_step raises mju_error, which without the shim
    // prints "Press Enter to exit" and waits on stdin.
    let dir = tempfile::tempdir().unwrap();
    let bodies: String = (0..4)
        .map(|i| {
            format!(
                r#"<body pos="0 0 {}"><freejoint/><geom size="0.1"/></body>"#,
                1.0 + 0.5 * i as f64
            )
        })
        .collect();
    let path = write_xml(
        dir.path(),
        "tiny_stack.xml",
        &format!(r#"<mujoco><size nstack="500"/><worldbody>{bodies}</worldbody></mujoco>"#),
    );
    let mut sim = Simulation::from_xml(&path).unwrap();
    sim.step().expect("apart, one step fits the stack");
    for i in 0..4 {
        sim.qpos_mut()[7 * i + 2] = 1.0 + 0.05 * i as f64;
    }
    let err = sim.step().unwrap_err();
    assert!(matches!(err, Error::Mujoco { call: "mj_step", .. }), "{err:?}");
    assert!(err.to_string().contains("Stack overflow"), "{err}");
    assert!(
        matches!(sim.step(), Err(Error::Poisoned)),
        "a failed call poisons the state"
    );
    sim.reset().unwrap();
    sim.step_n(10).expect("usable again after reset");
}

#[test]
fn cli_fails_fast_on_a_bad_model_with_stdin_closed() {
    let dir = tempfile::tempdir().unwrap();
    let bad = write_xml(dir.path(), "bad.xml", "<mujoco><worldbody><geom type=\"sphere\"");
    for stdin in [Stdio::null(), Stdio::piped()] {
        let start = Instant::now();
        let mut child = Command::new(env!("CARGO_BIN_EXE_beerpong"))
            .args(["info", "--model"])
            .arg(&bad)
            .stdin(stdin)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdin.take()); // closed, not just empty
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > Duration::from_secs(5) {
                child.kill().unwrap();
                panic!("beerpong info hung on a bad model");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!status.success());
        assert!(
            start.elapsed() < Duration::from_secs(1),
            "took {:?}",
            start.elapsed()
        );
        assert_eq!(stderr.trim().lines().count(), 1, "one-line error: {stderr}");
        assert!(stderr.starts_with("error: cannot load model"), "{stderr}");
    }
}

#[test]
fn cli_rejects_nonsense_arguments_without_panicking() {
    for args in [
        vec!["simulate", "--seconds", "-3"],
        vec!["simulate", "--seconds", "nan"],
        vec!["simulate", "--ball", "bowling"],
        vec!["info", "--model", "/no/such/file.xml"],
        vec!["frobnicate"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_beerpong"))
            .args(&args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(stderr.contains("error"), "{args:?}: {stderr}");
    }
}
