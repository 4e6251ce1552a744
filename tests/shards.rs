//! Sweeps split over batch schedulers' tasks: `--shard auto` from the
//! task's environment, a killed shard finished by `--resume`, `summarize`
//! naming missing and duplicated episodes, the Kubernetes manifest.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn beerpong() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_beerpong"));
    // The scheduler's variables of the machine running the tests, if any,
    // must not leak into what the tests set.
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
        "BEERPONG_SHARDS",
    ] {
        c.env_remove(var);
    }
    c
}

fn run(c: &mut Command) -> Output {
    c.output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The index of each line of a sweep's file, in file order.
fn indices(path: &Path) -> Vec<u64> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["index"]
                .as_u64()
                .unwrap()
        })
        .collect()
}

#[test]
fn shard_auto_takes_the_slice_from_slurm_or_kubernetes_and_says_what_is_missing() {
    // Outside a scheduler: an error naming the variables looked for.
    let out = run(beerpong().args(["sweep", "--episodes", "2", "--shard", "auto"]));
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.starts_with("error: --shard auto:")
            && err.contains("SLURM_ARRAY_TASK_ID")
            && err.contains("JOB_COMPLETION_INDEX"),
        "{err}"
    );
    // Task 6 of `--array=5-6`, a sweep of one episode: shard 2/2, nothing to
    // run (episode 0 is shard 1's).
    let out = run(beerpong()
        .args(["sweep", "--episodes", "1", "--shard", "auto", "--json"])
        .envs([
            ("SLURM_ARRAY_TASK_ID", "6"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "6"),
        ]));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("shard 2/2 from Slurm array task 6 of the array from 5"),
        "{}",
        stderr(&out)
    );
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(s["episodes"], 0);
    // A Kubernetes index with its count, a bad one, and a count missing.
    let k8s = |index: &str, shards: Option<&str>| {
        let mut c = beerpong();
        c.args(["sweep", "--episodes", "1", "--shard", "auto", "--json"])
            .env("JOB_COMPLETION_INDEX", index);
        if let Some(n) = shards {
            c.args(["--shards", n]);
        }
        run(&mut c)
    };
    let out = k8s("1", Some("2"));
    assert!(
        stderr(&out).contains("shard 2/2 from Kubernetes Indexed Job index 1"),
        "{}",
        stderr(&out)
    );
    let out = k8s("2", Some("2"));
    assert!(
        !out.status.success() && stderr(&out).contains("JOB_COMPLETION_INDEX = 2"),
        "{}",
        stderr(&out)
    );
    let out = k8s("0", None);
    assert!(
        !out.status.success() && stderr(&out).contains("BEERPONG_SHARDS is not set"),
        "{}",
        stderr(&out)
    );
    // --shards belongs to --shard auto; --resume needs a file.
    let out = run(beerpong().args(["sweep", "--episodes", "1", "--shards", "2"]));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let out = run(beerpong().args(["sweep", "--episodes", "1", "--resume"]));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn a_killed_shard_is_finished_by_resume_with_nothing_lost_or_twice() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("shard-1.jsonl");
    let sweep_from = |base: &str, resume: bool| {
        let mut c = beerpong();
        c.args([
            "sweep",
            "--episodes",
            "6",
            "--shard",
            "1/2",
            "--seed-base",
            base,
            "--planner",
            "seed",
        ])
        .args(["--json", "--out"])
        .arg(&file);
        if resume {
            c.arg("--resume");
        }
        c
    };
    let sweep = |resume| sweep_from("5", resume);
    // Killed once its first episode is written (of its three: 0, 2, 4).
    let mut child = sweep(false)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while std::fs::read_to_string(&file).map_or(true, |t| !t.contains('\n')) {
        assert!(start.elapsed() < Duration::from_secs(120), "no line written");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = indices(&file);
    assert!(!before.is_empty() && before.len() < 3, "{before:?}");
    // And as if it had died halfway through writing its next line.
    let whole = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&file, format!("{whole}{{\"index\":4,\"seed\":12")).unwrap();
    let out = run(beerpong().arg("summarize").arg(&file).arg("--json"));
    assert!(
        stderr(&out).contains(&format!("shard-1.jsonl:{}: a cut last line", before.len() + 1)),
        "{}",
        stderr(&out)
    );
    let out = run(&mut sweep(true));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&format!("{} of 3 done", before.len())),
        "{}",
        stderr(&out)
    );
    let mut after = indices(&file);
    assert_eq!(
        after[..before.len()],
        before[..],
        "the lines written before are kept"
    );
    after.sort();
    assert_eq!(after, [0, 2, 4], "each of the shard's episodes once");
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(s["episodes"], 3, "the summary is of the whole shard");
    // Resumed again: nothing left to run, nothing added.
    let out = run(&mut sweep(true));
    assert!(out.status.success() && stderr(&out).contains("3 of 3 done"));
    assert_eq!(indices(&file).len(), 3);
    // Another seed base is not this sweep: refused, the file untouched.
    let out = run(&mut sweep_from("6", true));
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("cannot resume") && stderr(&out).contains("has seed"),
        "{}",
        stderr(&out)
    );
    assert_eq!(indices(&file).len(), 3);
}

/// An episode line of index `k` of a sweep from seed base 9 of `size`.
fn episode(k: usize, size: Option<usize>) -> String {
    episode_from(9, k, size)
}

fn episode_from(base: u64, k: usize, size: Option<usize>) -> String {
    let (seed, target) = beerpong::harness::sweep::episode_seed(base, k, 6);
    let mut v = serde_json::json!({
        "index": k, "seed": seed, "target": target, "ball": "seed", "planner": "model",
        "hit": true, "landed_cup": k % 6, "miss_m": 0.001, "wall_time_s": 1.0,
        "sim_time_s": 10.0, "step_share": 0.9, "error": null
    });
    if let Some(n) = size {
        v["sweep_size"] = n.into();
    }
    v.to_string() + "\n"
}

#[test]
fn summarize_names_missing_and_duplicated_episodes() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, ks: &[usize], size: Option<usize>| {
        let path = dir.path().join(name);
        std::fs::write(&path, ks.iter().map(|&k| episode(k, size)).collect::<String>()).unwrap();
        path
    };
    let summarize = |files: &[&Path]| run(beerpong().arg("summarize").args(files).arg("--json"));
    // Exits 1 saying `text`, and still prints the summary.
    let incomplete = |files: &[&Path], text: &str| -> serde_json::Value {
        let out = summarize(files);
        assert_eq!(out.status.code(), Some(1));
        assert!(stderr(&out).contains(text), "{}", stderr(&out));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    // Shards 1 and 3 of 3 of a sweep of 6: shard 2's 1 and 4 are missing.
    let (a, c) = (write("a", &[0, 3], Some(6)), write("c", &[2, 5], Some(6)));
    let s = incomplete(
        &[&a, &c],
        "the sweep from seed base 9 is incomplete: indices 2 of 6 missing (1, 4)",
    );
    assert_eq!(s["episodes"], 4, "the summary is still printed");
    assert_eq!(s["sweeps"][0]["missing"], serde_json::json!([1, 4]));
    assert_eq!(s["sweeps"][0]["seed_base"], 9);
    // A shard merged twice: its episodes named, and counted once.
    let b = write("b", &[1, 4], Some(6));
    let s = incomplete(&[&a, &b, &c, &b], "2 given more than once (1, 4)");
    assert_eq!((s["episodes"].as_u64(), s["hits"].as_u64()), (Some(6), Some(6)));
    // All there: success, said in the text.
    let out = run(beerpong().arg("summarize").args([&a, &b, &c]));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("seed base 9: all 6 episodes of the sweep, each once"),
        "{text}"
    );
    // Two sweeps of the same indices from other seed bases: no duplicates,
    // each checked on its own (the second lacks its index 2).
    let one = dir.path().join("one");
    std::fs::write(
        &one,
        (0..3).map(|k| episode_from(1, k, Some(3))).collect::<String>(),
    )
    .unwrap();
    let three = dir.path().join("three");
    std::fs::write(&three, [0, 1].map(|k| episode_from(3, k, Some(3))).concat()).unwrap();
    let s = incomplete(
        &[&one, &three],
        "the sweep from seed base 3 is incomplete: indices 1 of 3 missing (2)",
    );
    assert_eq!(s["episodes"], 5);
    assert_eq!(s["sweeps"][0]["duplicated_count"], 0);
    // The last shard missing: the lines' sweep size tells.
    let out = summarize(&[&a, &b]);
    assert!(stderr(&out).contains("2 of 6 missing (2, 5)"), "{}", stderr(&out));
    // Lines from before the sweep size: a gap below the highest index.
    let old = write("old", &[0, 1, 3], None);
    let out = summarize(&[&old]);
    assert!(stderr(&out).contains("1 of 4 missing (2)"), "{}", stderr(&out));
}

#[test]
fn the_kubernetes_job_is_indexed_with_one_completion_per_shard() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/k8s");
    let text = std::fs::read_to_string(root.join("sweep-job.yaml")).unwrap();
    let job: serde_json::Value = serde_norway::from_str(&text).unwrap();
    assert_eq!(
        (job["apiVersion"].as_str(), job["kind"].as_str()),
        (Some("batch/v1"), Some("Job"))
    );
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"], "Indexed");
    let container = &spec["template"]["spec"]["containers"][0];
    let command: Vec<&str> = container["command"]
        .as_array()
        .into_iter()
        .chain(container["args"].as_array())
        .flatten()
        .flat_map(|a| a.as_str().unwrap().split_whitespace())
        .collect();
    let after = |flag: &str| {
        let at = command.iter().position(|a| *a == flag);
        at.and_then(|i| command.get(i + 1)).copied()
    };
    assert_eq!(after("--shard"), Some("auto"), "{command:?}");
    let shards: u64 = after("--shards").expect("--shards N").parse().unwrap();
    assert_eq!(spec["completions"].as_u64(), Some(shards));
    assert!(spec["parallelism"].as_u64().unwrap() <= shards);
    assert!(command.contains(&"--resume"), "a restarted pod resumes its file");
    // Each pod writes its own file, named by its index.
    let out = after("--out").unwrap();
    assert!(out.contains("$JOB_COMPLETION_INDEX"), "{out}");
    let mounts: BTreeMap<String, String> = container["volumeMounts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (
                m["name"].as_str().unwrap().into(),
                m["mountPath"].as_str().unwrap().into(),
            )
        })
        .collect();
    assert!(
        mounts.values().any(|p| out.starts_with(p.as_str())),
        "{out} on {mounts:?}"
    );
    // The threads of a pod are the CPUs it asks for.
    assert_eq!(
        container["resources"]["requests"]["cpu"].as_str(),
        after("--jobs"),
        "{container}"
    );
    let docker = std::fs::read_to_string(root.join("Dockerfile")).unwrap();
    assert!(docker.contains("FROM debian:bookworm") && docker.contains("libmujoco2.2.2"));
}
