#!/usr/bin/env bash
# One shard of a sweep per Slurm array task (`sweep --shard auto` reads the
# task's place in the array), its JSON lines in $OUT_DIR/shard-TASK.jsonl.
# Queue it with its merge: examples/slurm/submit.sh TASKS; or alone:
#   sbatch --array=1-4 --cpus-per-task=2 examples/slurm/sweep-array.sh
# Environment (passed on by sbatch): SWEEP, the sweep's size and options
# (default "--episodes 200"); OUT_DIR (default sweep-out, on a file system
# the nodes share); BEERPONG, the binary (default: beerpong on PATH).
# The threads of a task are its CPUs (--jobs = --cpus-per-task). With
# --resume a task re-run (`scontrol requeue JOB_TASK`) runs only what its
# file lacks.
#SBATCH --job-name=beerpong-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=beerpong-sweep-%A_%a.out
set -euo pipefail
: "${SWEEP:=--episodes 200}"
: "${OUT_DIR:=sweep-out}"
: "${BEERPONG:=beerpong}"
mkdir -p "$OUT_DIR"
# shellcheck disable=SC2086 # SWEEP is a list of options
exec "$BEERPONG" sweep $SWEEP --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard auto --resume \
  --out "$OUT_DIR/shard-$SLURM_ARRAY_TASK_ID.jsonl"
