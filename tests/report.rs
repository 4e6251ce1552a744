//! `beerpong report`: a page built from hand-written sweep lines (games and
//! episodes, both planners) stands alone, its figures decode at the size
//! the page gives them, and it writes the rates the lines give; bad input
//! is refused with the right error.

use base64::Engine;
use beerpong::Error;
use beerpong::harness::report;
use beerpong::harness::sensitivity::wilson;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A throw at `target` that came down `d` (dx, dy, m) from its rim and
/// rested in `landed`.
fn throw(target: usize, landed: Option<usize>, d: [f64; 2]) -> Value {
    let rim = [1.5 + 0.078 * target as f64, 0.0];
    let landing = [rim[0] + d[0], rim[1] + d[1]];
    json!({
        "target": target, "landed_cup": landed, "miss_m": d[0].hypot(d[1]),
        "observed_landing": landing, "landing": landing, "target_rim": rim
    })
}

/// A game line as `sweep --games` writes it.
fn game(index: usize, planner: &str, throws: Vec<Value>) -> String {
    let hits = throws.iter().filter(|t| !t["landed_cup"].is_null()).count();
    let cleared = hits == 6;
    json!({
        "index": index, "error": null, "game_seed": 100 + index,
        "seed": 100 + index, "rack": "six", "table": "seed", "ball": "seed",
        "planner": planner, "world": null, "throws": throws.len(), "hits": hits,
        "cleared": cleared, "cups_left": 6 - hits,
        "throws_to_clear": if cleared { json!(throws.len()) } else { json!(null) },
        "throw_log": throws, "sim_time_s": 80.0, "wall_time_s": 35.0
    })
    .to_string()
}

fn episode(index: usize, planner: &str, hit: bool) -> String {
    let target = index % 6;
    json!({
        "index": index, "seed": index, "target": target, "ball": "seed", "planner": planner,
        "table": "seed", "rack": "six", "hit": hit, "landed_cup": if hit { json!(target) } else { json!(null) },
        "miss_m": 0.01, "wall_time_s": 5.0, "sim_time_s": 8.0, "step_share": 0.5, "error": null
    })
    .to_string()
}

/// Model: 6/6 (cleared in 6) and 6 of 8 (cleared in 8); seed: 1 of 5 and
/// a failed game; episodes: model 4 of 6, seed 0 of 6.
fn write_inputs(dir: &Path) -> Vec<PathBuf> {
    let hit = |k| throw(k, Some(k), [0.004, -0.003]);
    let model = [
        game(0, "model", (0..6).map(hit).collect()),
        game(
            1,
            "model",
            vec![
                hit(0),
                throw(1, None, [0.06, 0.01]),
                hit(1),
                throw(4, None, [-0.5, 0.4]),
                hit(2),
                throw(3, Some(4), [0.03, 0.05]),
                hit(3),
                hit(5),
            ],
        ),
    ];
    let seed = [
        game(
            0,
            "seed",
            (0..5)
                .map(|k| throw(k, (k == 2).then_some(k), [0.09, 0.0]))
                .collect(),
        ),
        json!({"index": 1, "error": "the hand closed on nothing", "game_seed": 7}).to_string(),
    ];
    let episodes: Vec<String> = (0..6)
        .map(|i| episode(i, "model", i < 4))
        .chain((0..6).map(|i| episode(i, "seed", false)))
        .collect();
    let files = [
        ("model.jsonl", model.join("\n")),
        ("seed.jsonl", seed.join("\n\n")),
        ("episodes.jsonl", episodes.join("\n")),
    ];
    files
        .iter()
        .map(|(name, text)| {
            let p = dir.join(name);
            std::fs::write(&p, format!("{text}\n")).unwrap();
            p
        })
        .collect()
}

/// The `<img>` tags' width, height and decoded PNG.
fn images(html: &str) -> Vec<(u32, u32, image::DynamicImage)> {
    let attr = |tag: &str, name: &str| -> String {
        let start = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        tag[start..start + tag[start..].find('"').unwrap()].to_owned()
    };
    html.split("<img ")
        .skip(1)
        .map(|rest| {
            let tag = &rest[..rest.find('>').unwrap()];
            let src = attr(tag, "src");
            let b64 = src.strip_prefix("data:image/png;base64,").expect("an inline PNG");
            let png = base64::engine::general_purpose::STANDARD.decode(b64).unwrap();
            let img = image::load_from_memory_with_format(&png, image::ImageFormat::Png).unwrap();
            (
                attr(tag, "width").parse().unwrap(),
                attr(tag, "height").parse().unwrap(),
                img,
            )
        })
        .collect()
}

/// The table row of a planner (`<tr id="seed-seed-six-model">` ... `</tr>`).
fn row<'a>(html: &'a str, planner: &str) -> &'a str {
    let start = html
        .find(&format!("<tr id=\"seed-seed-six-{planner}\">"))
        .unwrap();
    &html[start..start + html[start..].find("</tr>").unwrap()]
}

fn rate(hits: usize, n: usize) -> String {
    let (lo, hi) = wilson(hits, n);
    let p = 100.0 * hits as f64 / n as f64;
    format!("{hits}/{n} = {p:.1} % ({:.1}–{:.1})", 100.0 * lo, 100.0 * hi)
}

#[test]
fn a_report_stands_alone_and_writes_the_rates_of_its_lines() {
    let dir = tempfile::tempdir().unwrap();
    let files = write_inputs(dir.path());
    let out = dir.path().join("out/report");
    let w = report::write(&files, &out).unwrap();
    assert_eq!((w.games, w.episodes, w.sections), (4, 12, 1));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(w.index, out.join("index.html"));
    for outside in [
        "http://", "https://", "href=", "url(", "@import", "<script", "<link",
    ] {
        assert!(!html.contains(outside), "{outside} in the page");
    }
    assert_eq!(
        html.matches("src=\"").count(),
        html.matches("src=\"data:image/png;base64,").count()
    );
    let imgs = images(&html);
    // Per planner: around the target, around the rack, per cup, by throw,
    // throws to clear, episodes per cup.
    assert_eq!(imgs.len(), 12);
    for (w, h, img) in &imgs {
        assert_eq!((img.width(), img.height()), (*w, *h));
        assert!([report::plots::CHART, report::plots::SCATTER].contains(&(*w, *h)));
    }
    assert!(html.contains("model planner") && html.contains("seed planner"));
    let (model, seed) = (row(&html, "model"), row(&html, "seed"));
    assert!(model.contains(&rate(12, 14)), "{model}");
    assert!(model.contains(&rate(4, 6)), "{model}");
    assert!(seed.contains(&rate(1, 5)), "{seed}");
    assert!(seed.contains(&rate(0, 6)), "{seed}");
    // From the fourth throw: model 3/3 and 4/5 (a throw into the wrong cup
    // is still a ball in a cup); seed 0/2.
    assert!(
        model.contains(&format!("\"from-fourth\">{}", rate(7, 8))),
        "{model}"
    );
    assert!(
        seed.contains(&format!("\"from-fourth\">{}", rate(0, 2))),
        "{seed}"
    );
    // Model: both cleared, in 6 and 8 (median 6, 90th percentile 8); seed:
    // one game failed.
    assert!(model.contains("<td>6, 8</td>"), "{model}");
    assert!(seed.contains("<td>2</td><td>1</td><td>0</td>"), "{seed}");
    // The model planner's column comes first.
    assert!(html.find("seed-seed-six-model") < html.find("seed-seed-six-seed"));
}

#[test]
fn lines_from_before_the_rim_and_layout_were_recorded_still_read() {
    let dir = tempfile::tempdir().unwrap();
    let mut old = game(0, "model", vec![throw(0, Some(0), [0.0, 0.0])]);
    old = old.replace(",\"target_rim\":[1.5,0.0]", "");
    assert!(!old.contains("target_rim"));
    let episode = episode(0, "seed", true)
        .replace(",\"table\":\"seed\"", "")
        .replace(",\"rack\":\"six\"", "");
    let (a, b) = (dir.path().join("a.jsonl"), dir.path().join("b.jsonl"));
    std::fs::write(&a, old).unwrap();
    std::fs::write(&b, episode).unwrap();
    let input = report::data::read(&[a.clone(), b.clone()]).unwrap();
    let sections = input.sections();
    assert_eq!(sections.len(), 2);
    assert_eq!(
        sections[1].0.title(),
        "seed ball, table not recorded, rack not recorded"
    );
    // No rim: the landing cannot be placed, the game still counts.
    assert!(report::data::offsets(sections[0].1[0]).is_empty());
    let w = report::write(&[a, b], &dir.path().join("out")).unwrap();
    assert_eq!((w.games, w.episodes, w.sections), (1, 1, 2));
}

#[test]
fn bad_input_is_refused_with_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let missing = dir.path().join("none.jsonl");
    match report::write(std::slice::from_ref(&missing), &out).unwrap_err() {
        Error::Io { path, .. } => assert_eq!(path, missing),
        other => panic!("{other:?}"),
    }
    let bad = dir.path().join("bad.jsonl");
    let good = game(0, "model", vec![throw(0, Some(0), [0.0, 0.0])]);
    std::fs::write(
        &bad,
        format!("{good}\n{{\"index\": 1, \"game_seed\": 3, \"throws\": \"x\"\n"),
    )
    .unwrap();
    let err = report::write(std::slice::from_ref(&bad), &out).unwrap_err();
    match &err {
        Error::Parse { path, line, .. } => assert_eq!((path, *line), (&bad, 2)),
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("bad.jsonl:2:"), "{err}");
    let empty = dir.path().join("empty.jsonl");
    std::fs::write(&empty, "\n\n").unwrap();
    match report::write(std::slice::from_ref(&empty), &out).unwrap_err() {
        Error::EmptyInput { paths } => assert_eq!(paths, vec![empty.clone()]),
        other => panic!("{other:?}"),
    }
    assert!(!out.exists(), "bad input leaves no folder behind");
    // An --out under a file cannot be made.
    let good_file = dir.path().join("good.jsonl");
    std::fs::write(&good_file, &good).unwrap();
    let under_file = good_file.join("out");
    match report::write(std::slice::from_ref(&good_file), &under_file).unwrap_err() {
        Error::Io { path, .. } => assert_eq!(path, under_file),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_command_writes_the_page_or_one_line_of_error() {
    let dir = tempfile::tempdir().unwrap();
    let files = write_inputs(dir.path());
    let out = dir.path().join("page");
    let run = |args: &[&std::ffi::OsStr]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_beerpong"))
            .arg("report")
            .args(args)
            .output()
            .unwrap()
    };
    let mut args: Vec<&std::ffi::OsStr> = files.iter().map(|f| f.as_os_str()).collect();
    args.extend(["--out".as_ref(), out.as_os_str(), "--json".as_ref()]);
    let ok = run(&args);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    let j: Value = serde_json::from_slice(&ok.stdout).unwrap();
    assert_eq!(j["games"], 4);
    assert!(out.join("index.html").is_file());
    let missing = dir.path().join("none.jsonl");
    let bad = run(&[missing.as_os_str(), "--out".as_ref(), out.as_os_str()]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.starts_with("error: ") && stderr.contains("none.jsonl"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}
