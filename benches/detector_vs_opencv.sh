#!/usr/bin/env bash
# Ball detector speed and accuracy: beerpong's Rust detector against OpenCV's
# SimpleBlobDetector and inRange + connectedComponentsWithStats, on the same
# saved 640x480 frames, in one script run (single-threaded, same machine).
# Makes a virtualenv with opencv-python-headless under target/bench-venv.
# Usage: benches/detector_vs_opencv.sh [NFRAMES] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-100}
repeats=${2:-20}
frames=target/bench-frames
venv=target/bench-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q opencv-python-headless numpy
fi
cargo build --release -q
rm -rf "$frames"
half=$(( n / 2 ))
./target/release/beerpong detect-eval --seeds "$half" --ball seed --frames "$frames/seed" >/dev/null
./target/release/beerpong detect-eval --seeds "$(( n - half ))" --ball pingpong --frames "$frames/pp" >/dev/null
mkdir -p "$frames/all"
cat "$frames/seed/truth.jsonl" "$frames/pp/truth.jsonl" > "$frames/all/truth.jsonl"
ln -sf "$PWD/$frames"/seed/*.png "$PWD/$frames"/pp/*.png "$frames/all/"
rust=$(cargo bench -q --bench detector -- "$frames/all" "$repeats")
ocv=$(OMP_NUM_THREADS=1 "$venv/bin/python" benches/opencv_blobs.py "$frames/all" "$repeats")
echo "$rust"
echo "$ocv"
"$venv/bin/python" - "$rust" "$ocv" <<'PY'
import json, sys
rust = json.loads(sys.argv[1])
rows = [json.loads(l) for l in sys.argv[2].splitlines()]
ver = rows[-1]["opencv"]; rows = rows[:-1]
print(f"\n{'detector':58} {'median ms':>9} {'missed':>6} {'FP':>4} {'med err px':>10} {'worst px':>8}")
for r in [rust] + rows:
    print(f"{r['detector']:58} {r['median_ms']:9.3f} {r['missed']:6d} {r['false_positives']:4d} {r['median_err_px']:10.3f} {r['worst_err_px']:8.3f}")
for r in rows:
    print(f"speed-up of beerpong over {r['detector']}: {r['median_ms'] / rust['median_ms']:.2f}x")
print(f"(OpenCV {ver}, {rust['frames']} frames)")
PY
