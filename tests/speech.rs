//! Called shots by voice: every cup name of both racks spoken by espeak-ng
//! at two voices and two speeds, clean and with white noise at 20 dB SNR,
//! recognised offline by PocketSphinx. Prints the accuracy table and the
//! time to recognise against the audio's length (the README's figures).

use beerpong::brain::names::cup_names;
use beerpong::layout::{Layout, Rack, Table};
use beerpong::speech::{Heard, Listener, MIN_CONFIDENCE, wav};
use rand::{RngExt, SeedableRng};
use std::path::Path;
use std::process::Command;
use std::time::Instant;

const VOICES: [&str; 2] = ["en-us", "en-gb"];
const SPEEDS: [u32; 2] = [130, 170];

/// `text` spoken into `path` by espeak-ng; a missing espeak-ng fails the
/// test (CI installs it: `.ci/setup`).
/// Writes `samples` zero samples as a 16-bit WAV of `channels` at `rate` Hz.
fn write_silence(path: &Path, channels: u16, rate: u32, samples: usize) {
    let spec = hound::WavSpec {
        channels,
        sample_rate: rate,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    (0..samples).for_each(|_| w.write_sample(0i16).unwrap());
    w.finalize().unwrap();
}

fn speak(text: &str, voice: &str, speed: u32, path: &Path) {
    let status = Command::new("espeak-ng")
        .args([
            "-w",
            path.to_str().unwrap(),
            "-v",
            voice,
            "-s",
            &speed.to_string(),
            text,
        ])
        .status()
        .expect("espeak-ng not found: install the Debian package `espeak-ng` (.ci/setup does)");
    assert!(status.success(), "espeak-ng failed on {text:?}");
}

/// `path` with white noise added at `snr_db` (seeded), written to `out`.
fn add_noise(path: &Path, out: &Path, snr_db: f64, seed: u64) {
    let mut r = hound::WavReader::open(path).unwrap();
    let spec = r.spec();
    let x: Vec<f64> = r.samples::<i16>().map(|s| s.unwrap() as f64).collect();
    let power = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    let sigma = (power / 10f64.powf(snr_db / 10.0)).sqrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut w = hound::WavWriter::create(out, spec).unwrap();
    for v in x {
        // Box-Muller: a normal deviate from two uniform ones.
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-12), rng.random());
        let n = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
        w.write_sample((v + sigma * n).clamp(-32768.0, 32767.0) as i16)
            .unwrap();
    }
    w.finalize().unwrap();
}

/// `a` and `b` (16-bit mono WAVs at one rate) added, written to `out`.
fn mix_wavs(a: &Path, b: &Path, out: &Path) {
    let read = |p: &Path| -> (hound::WavSpec, Vec<i32>) {
        let mut r = hound::WavReader::open(p).unwrap();
        (r.spec(), r.samples::<i16>().map(|s| s.unwrap() as i32).collect())
    };
    let ((spec, x), (_, y)) = (read(a), read(b));
    let mut w = hound::WavWriter::create(out, spec).unwrap();
    for i in 0..x.len().max(y.len()) {
        let v = x.get(i).unwrap_or(&0) + y.get(i).unwrap_or(&0);
        w.write_sample(v.clamp(-32768, 32767) as i16).unwrap();
    }
    w.finalize().unwrap();
}

#[derive(Default, Debug)]
struct Tally {
    right: usize,
    wrong: usize,
    not_understood: usize,
}

#[test]
fn every_cup_name_spoken_is_recognised_and_noise_gives_no_wrong_cup() {
    let dir = tempfile::tempdir().unwrap();
    let (mut clean, mut noisy) = (Tally::default(), Tally::default());
    let (mut audio_s, mut decode_s) = (0.0, 0.0);
    let mut least_right = 1.0f64;
    let mut wrong = Vec::new();
    for rack in [Rack::Six, Rack::Ten] {
        let l = Layout::new(Table::Seed, rack);
        let mut listener = Listener::new(l).expect("PocketSphinx and its model (.ci/setup installs them)");
        let names = cup_names(&l.spots(), Table::Seed.cup().rim_radius).unwrap();
        for (cup, name) in names.iter().enumerate() {
            for voice in VOICES {
                for speed in SPEEDS {
                    let path = dir
                        .path()
                        .join(format!("{}-{voice}-{speed}.wav", name.replace(' ', "_")));
                    speak(name, voice, speed, &path);
                    let noisy_path = path.with_extension("noisy.wav");
                    add_noise(&path, &noisy_path, 20.0, cup as u64 * 7 + speed as u64);
                    for (p, tally) in [(&path, &mut clean), (&noisy_path, &mut noisy)] {
                        let start = Instant::now();
                        // As `listen` and `--voice` hear it: no cup where
                        // the words name none or the confidence is short.
                        let heard = listener.listen(p, &names, names.len());
                        decode_s += start.elapsed().as_secs_f64();
                        audio_s += wav::read_16k(p).unwrap().len() as f64 / wav::RATE as f64;
                        match heard {
                            Ok(h) if h.cup == Some(cup) => {
                                tally.right += 1;
                                least_right = least_right.min(h.confidence);
                            }
                            Ok(Heard {
                                cup: Some(k),
                                text,
                                confidence,
                            }) => {
                                tally.wrong += 1;
                                wrong.push(format!(
                                    "{rack:?} {name:?} {voice} {speed}: heard {text:?} (cup {k}, confidence {confidence:.3})"
                                ));
                            }
                            other => {
                                tally.not_understood += 1;
                                eprintln!("not understood: {rack:?} {name:?} {voice} {speed}: {other:?}");
                            }
                        }
                    }
                }
            }
        }
    }
    eprintln!(
        "clean: {clean:?}\n20 dB SNR: {noisy:?}\naudio {audio_s:.1} s decoded in {decode_s:.1} s\nleast confidence of a right call: {least_right:.3}"
    );
    for w in &wrong {
        eprintln!("wrong: {w}");
    }
    assert_eq!(
        clean.right,
        clean.right + clean.wrong + clean.not_understood,
        "clean calls not all right"
    );
    assert!(wrong.is_empty(), "{} wrong cups", wrong.len());
}

#[test]
fn nothing_heard_and_bad_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let silence = dir.path().join("silence.wav");
    write_silence(&silence, 1, 8000, 8000);
    let mut listener = Listener::new(Layout::default()).unwrap();
    assert!(matches!(
        listener.words(&silence),
        Err(beerpong::Error::NothingHeard { .. })
    ));
    let junk = dir.path().join("junk.wav");
    std::fs::write(&junk, "RIFF").unwrap();
    assert!(matches!(
        listener.words(&junk),
        Err(beerpong::Error::BadWav { .. })
    ));
}

#[test]
fn listen_prints_what_it_heard_and_a_voice_call_naming_no_cup_throws_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let wav = dir.path().join("call.wav");
    speak("cup three", "en-us", 150, &wav);
    let out = Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(["listen", wav.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["text"].as_str(), v["cup"].as_u64()),
        (Some("cup three"), Some(3)),
        "{v}"
    );
    assert!(
        v["confidence"].as_f64().is_some_and(|c| (0.0..=1.0).contains(&c)),
        "{v}"
    );
    // Silence: an error at once, before any simulation.
    let silent = dir.path().join("silent.wav");
    write_silence(&silent, 2, 44_100, 44_100);
    for args in [vec!["play", "--voice"], vec!["game", "--voice"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_beerpong"))
            .args(args.iter().copied().chain([silent.to_str().unwrap()]))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains("nothing heard"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_call_of_the_other_rack_or_two_calls_at_once_name_no_cup() {
    let dir = tempfile::tempdir().unwrap();
    let six = Layout::new(Table::Seed, Rack::Six);
    let names = cup_names(&six.spots(), Table::Seed.cup().rim_radius).unwrap();
    let mut listener = Listener::new(six).unwrap();
    // Names of the ten-rack that the six-rack lacks: heard as themselves,
    // no cup of this rack (a grammar of the six names alone forced them
    // onto six-rack cups).
    for (i, call) in ["third left", "second right", "back centre left"]
        .iter()
        .enumerate()
    {
        let wav = dir.path().join(format!("ten{i}.wav"));
        speak(call, "en-us", 150, &wav);
        let h = listener.listen(&wav, &names, names.len()).unwrap();
        assert_eq!(h.cup, None, "{call:?} heard as {h:?}");
        assert!(
            h.text.replace("center", "centre").contains(call),
            "{call:?} heard as {h:?}"
        );
    }
    // Two calls spoken at once ("second right" and "back right" over each
    // other, a ten-rack): heard as "third right", a cup neither named, but
    // the lattice is split between "third" and "back", and nothing is
    // named.
    let ten = Layout::new(Table::Seed, Rack::Ten);
    let ten_names = cup_names(&ten.spots(), Table::Seed.cup().rim_radius).unwrap();
    let (pa, pb, mix) = (
        dir.path().join("a.wav"),
        dir.path().join("b.wav"),
        dir.path().join("mix.wav"),
    );
    speak("second right", "en-us", 150, &pa);
    speak("back right", "en-us", 150, &pb);
    mix_wavs(&pa, &pb, &mix);
    let h = Listener::new(ten)
        .unwrap()
        .listen(&mix, &ten_names, ten_names.len())
        .unwrap();
    assert!(
        h.cup.is_none() && h.confidence < MIN_CONFIDENCE,
        "two calls at once: {h:?}"
    );
    // Through the command line: an error naming the confidence, no throw.
    let out = Command::new(env!("CARGO_BIN_EXE_beerpong"))
        .args(["play", "--rack", "ten", "--voice", mix.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("confidence"), "{err}");
}
