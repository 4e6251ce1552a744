//! The scene passes MuJoCo's own `mujoco-testxml` (Debian's libmujoco-samples):
//! it loads, saves and reloads to the same model.

use std::process::Command;

#[test]
fn scene_files_pass_mujoco_testxml() {
    // testxml writes `_tempfile_.xml` next to the model: work on a copy.
    let dir = tempfile::tempdir().unwrap();
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    for entry in std::fs::read_dir(&src).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.path().join(entry.file_name())).unwrap();
    }
    for scene in ["scene.xml", "scene_pingpong.xml"] {
        let out = Command::new("mujoco-testxml")
            .arg(dir.path().join(scene))
            .output()
            .expect("mujoco-testxml (package libmujoco-samples) must be installed: make setup");
        let text = String::from_utf8_lossy(&out.stdout);
        let diff: f64 = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("Max difference :"))
            .unwrap_or_else(|| panic!("{scene}: testxml failed:\n{text}"))
            .trim()
            .parse()
            .unwrap();
        assert!(diff < 1e-5, "{scene}: saved model differs by {diff}");
    }
}
