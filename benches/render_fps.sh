#!/usr/bin/env bash
# Offscreen rendering speed of the overhead camera: EGL against OSMesa, at
# 320x240 and 640x480, in one script run on this machine.
# Usage: benches/render_fps.sh [FRAMES]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-100}
cargo bench --bench render_fps --no-run -q 2>/dev/null
for size in "320 240" "640 480"; do
  for gl in egl osmesa; do
    MUJOCO_GL=$gl cargo bench -q --bench render_fps -- $size "$frames"
  done
done
