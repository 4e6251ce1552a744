#!/usr/bin/env bash
# The report as a person opens it: builds beerpong, plays a small game
# sweep per planner (or takes the JSON-lines files given as arguments),
# writes the report and takes a screenshot of it with headless Chromium,
# network off, into examples/report/screenshot.png.
#
#   examples/report/screenshot.sh                 # 4 games per planner, ~5 min on one core
#   examples/report/screenshot.sh a.jsonl b.jsonl  # report of these files
#
# GAMES, MAX_THROWS, JOBS, BALL (default pingpong) and WORLD (default
# realistic) change the sweep.
set -euo pipefail
cd "$(dirname "$0")/../.."
here=examples/report
work=${WORK:-target/report-example}
mkdir -p "$work"

if ! command -v chromium >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "installing chromium" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >&2
    apt-get install -y -q --no-install-recommends chromium >&2
  else
    echo "chromium is missing; run as root:" >&2
    echo "  apt-get install -y --no-install-recommends chromium" >&2
    exit 1
  fi
fi

nice cargo build --release
bin=target/release/beerpong

if [ $# -gt 0 ]; then
  files=("$@")
else
  files=()
  for planner in model seed; do
    f="$work/games-$planner.jsonl"
    "$bin" sweep --games "${GAMES:-4}" --max-throws "${MAX_THROWS:-12}" --jobs "${JOBS:-1}" \
      --ball "${BALL:-pingpong}" --world "${WORLD:-realistic}" --planner "$planner" --out "$f"
    files+=("$f")
  done
fi

"$bin" report "${files[@]}" --out "$work/page"
page="$(realpath "$work/page/index.html")"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
  --disable-component-update --disable-sync --no-first-run --user-data-dir="$profile" \
  --hide-scrollbars --window-size=1200,2000 --screenshot="$here/screenshot.png" "file://$page" 2>/dev/null
echo "screenshot: $here/screenshot.png (of $page)"
