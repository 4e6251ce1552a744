#!/usr/bin/env bash
# Issue 11's throughput ratios, each against its reference in the same run:
#  - the brain's overhead: a whole `play` episode's wall time against the
#    wall time its world spent stepping (the same episode's steps, timed in
#    the same process: `world_step_s`); each `play` is a process of its
#    own, so its episode pays what a process pays once (the first frame's
#    shaders, the colour tables). The same ratio per episode of the
#    `sweep --jobs 1` below, one process, is the episode's own;
#  - `sweep --jobs 2` against `--jobs 1` on the same episodes (the ideal is
#    the number of free cores), 4 x EPISODES of them, in two rounds: the last episode of a
#    sweep runs alone while the other worker idles, half an episode's time
#    on average, which a short sweep feels and a long one does not (print
#    both: the first 2 x EPISODES of each are timed too);
#    Its lines split out the camera's images (`imaging_s`: rendering and
#    the sensor's noise, on the CPU here), the floor under the overhead;
#  - the wall time an episode on one core: the same `sweep --jobs 1` of
#    2 x EPISODES pinned to one core (`taskset`), so that Mesa's
#    rasterising threads share it too;
#  - the robot's pick-to-release cycle (simulated s) against TossingBot's
#    7.2 s a cycle.
# Usage: benches/throughput.sh [EPISODES]   (default 10)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-10}
cargo build --release -q
bin=target/release/beerpong
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in $(seq 1 "$n"); do
  "$bin" play --seed "$s" --target $((s % 6)) --world realistic --json > "$tmp/play_$s.json"
done
python3 - "$tmp" "$n" <<'PY'
import json, statistics, sys
tmp, n = sys.argv[1], int(sys.argv[2])
runs = [json.load(open(f"{tmp}/play_{s}.json")) for s in range(1, n + 1)]
over = [r["wall_time_s"] / r["world_step_s"] for r in runs]
cycle = [r["cycle_s"]["total"] for r in runs if r.get("cycle_s")]
wall = [r["wall_time_s"] for r in runs]
print(f"play, {n} realistic episodes: wall {statistics.median(wall):.2f} s an episode (median), "
      f"{sum(r['hit'] for r in runs)} hits")
print(f"brain overhead (episode wall / its world's stepping): median {statistics.median(over):.2f}x "
      f"(range {min(over):.2f}-{max(over):.2f}); goal <= 1.3x")
print(f"pick-to-release cycle: median {statistics.median(cycle):.2f} s simulated; "
      f"TossingBot 7.2 s: {7.2 / statistics.median(cycle):.2f}x its rate")
PY
# Two rounds, each sweep size with --jobs 1 then --jobs 2: this shared
# machine's speed drifts by tens of percent over minutes, so each ratio is
# taken within a round and the rounds are printed side by side.
for round in 1 2; do
  for size in $((2 * n)) $((4 * n)); do
    for jobs in 1 2; do
      start=$(date +%s.%N)
      "$bin" sweep --episodes "$size" --jobs "$jobs" --world realistic --out "$tmp/sweep_${size}_$jobs.jsonl" > /dev/null
      end=$(date +%s.%N)
      echo "$round $size $jobs $start $end" >> "$tmp/sweeps"
    done
  done
done
taskset -c 0 "$bin" sweep --episodes $((2 * n)) --jobs 1 --world realistic --out "$tmp/one_core.jsonl" > /dev/null
python3 - "$tmp/sweeps" "$(nproc)" "$tmp/sweep_$((4 * n))_1.jsonl" "$tmp/one_core.jsonl" <<'PY'
import json, statistics, sys
lines = [json.loads(l) for l in open(sys.argv[3])]
lines = [l for l in lines if l.get("world_step_s")]
over = [l["wall_time_s"] / l["world_step_s"] for l in lines]
wall = [l["wall_time_s"] for l in lines]
print(f"sweep --jobs 1, {len(lines)} realistic episodes in one process: wall {statistics.median(wall):.2f} s an episode "
      f"(median), brain overhead median {statistics.median(over):.2f}x (range {min(over):.2f}-{max(over):.2f}); goal <= 1.3x")
imaged = [l for l in lines if l.get("imaging_s") is not None]
if imaged:
    # The camera's images are rendered on the CPU (llvmpipe) and counted
    # in the overhead: the floor a brain that thinks in no time would reach.
    med = lambda xs: statistics.median(xs)
    print(f"  of it the camera's images: {1e3 * med([l['imaging_s'] for l in imaged]):.0f} ms an episode (median); "
          f"(world stepping + images) / world stepping {med([1 + l['imaging_s'] / l['world_step_s'] for l in imaged]):.2f}x, "
          f"the rest of the brain {med([(l['wall_time_s'] - l['imaging_s']) / l['world_step_s'] - 1 for l in imaged]):.2f}x of it")
one = [l["wall_time_s"] for l in map(json.loads, open(sys.argv[4])) if l.get("world_step_s")]
print(f"sweep --jobs 1 on one core (taskset -c 0), {len(one)} episodes: wall {statistics.median(one):.2f} s an episode "
      f"(median; goal <= 0.6 s)")
rows = [l.split() for l in open(sys.argv[1])]
t = {(int(r), int(n), int(j)): float(e) - float(s) for r, n, j, s, e in rows}
for n in sorted({n for _, n, _ in t}):
    rounds = sorted({r for r, m, _ in t if m == n})
    each = ", ".join(f"{t[(r, n, 1)]:.1f} s against {t[(r, n, 2)]:.1f} s: {t[(r, n, 1)] / t[(r, n, 2)]:.2f}x" for r in rounds)
    print(f"sweep of {n} episodes, --jobs 1 against --jobs 2 on {sys.argv[2]} cores, round by round: {each} "
          f"(goal >= 1.9x; the other load on the machine counts)")
PY
