#!/usr/bin/env bash
# Steps per second of beerpong's Simulation::step against Debian's
# mujoco-testspeed on the same model, same step count, same control noise,
# alternating runs in one script. Prints each pair, the median of the
# per-round ratios and the ratio of the best rounds (least disturbed by
# other load on the machine). Then the same for beerpong's steps leaving the
# rack out (`Simulation::step_without_fixed_tail`), as an episode's are
# while every ball is clear of it.
# Usage: benches/step_speed.sh [MODEL] [NSTEP] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
model=${1:-mjcf/scene.xml}
nstep=${2:-20000}
rounds=${3:-5}
command -v mujoco-testspeed >/dev/null || { echo "needs mujoco-testspeed: apt-get install libmujoco-samples" >&2; exit 1; }
cargo bench --bench step_speed --no-run -q 2>/dev/null
bin=$(cargo bench --bench step_speed --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\)).*/\1/p' | tail -1)
ratios=(); refs=(); ourss=(); lean_ratios=()
for r in $(seq "$rounds"); do
  ref=$(mujoco-testspeed "$model" "$nstep" 1 0.01 | sed -n 's/ *Steps per second *: *//p')
  ours=$("$bin" "$model" "$nstep" | sed -n 's/ *Steps per second *: *//p')
  lean=$("$bin" "$model" "$nstep" lean | sed -n 's/ *Steps per second *: *//p')
  ratio=$(awk "BEGIN{printf \"%.3f\", $ours/$ref}")
  lean_ratio=$(awk "BEGIN{printf \"%.3f\", $lean/$ref}")
  ratios+=("$ratio"); refs+=("$ref"); ourss+=("$ours"); lean_ratios+=("$lean_ratio")
  echo "round $r: mujoco-testspeed $ref steps/s, beerpong $ours steps/s, ratio $ratio; leaving the rack out $lean steps/s, ratio $lean_ratio"
done
median_of() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
median=$(median_of "${ratios[@]}")
best_ref=$(printf '%s\n' "${refs[@]}" | sort -n | tail -1)
best_ours=$(printf '%s\n' "${ourss[@]}" | sort -n | tail -1)
echo "median ratio (beerpong / mujoco-testspeed) over $rounds rounds: $median"
echo "best of $rounds: mujoco-testspeed $best_ref steps/s, beerpong $best_ours steps/s, ratio $(awk "BEGIN{printf \"%.3f\", $best_ours/$best_ref}")"
echo "median ratio leaving the rack out (beerpong / mujoco-testspeed) over $rounds rounds: $(median_of "${lean_ratios[@]}")"
