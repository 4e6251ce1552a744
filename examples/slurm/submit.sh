#!/usr/bin/env bash
# Queues a sweep as a Slurm array of TASKS shards and the job that merges
# them when all have succeeded; prints the two job ids.
#   SWEEP="--episodes 200" CPUS=2 examples/slurm/submit.sh 4
# Environment: SWEEP, OUT_DIR, BEERPONG as in sweep-array.sh; CPUS, the
# CPUs (= sweep threads) per task (default 2). More arguments go to both
# sbatch calls (e.g. --partition=NAME).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tasks=${1:?usage: submit.sh TASKS [SBATCH OPTIONS...]}
shift
array=$(sbatch --parsable --export=ALL --array="1-$tasks" --cpus-per-task="${CPUS:-2}" "$@" \
  "$here/sweep-array.sh")
array=${array%%;*}
# A task that fails cancels the merge rather than leaving it waiting.
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" --kill-on-invalid-dep=yes "$@" \
  "$here/merge.sh")
echo "${array} ${merge%%;*}"
