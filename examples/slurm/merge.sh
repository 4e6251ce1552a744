#!/usr/bin/env bash
# Merges the shards of examples/slurm/sweep-array.sh once every task has
# succeeded (submit.sh queues it with --dependency=afterok:ARRAY_JOB): the
# summary ($OUT_DIR/summary.txt, .json) and the report ($OUT_DIR/report/).
# `summarize` fails, naming them, if episodes are missing or come twice.
#SBATCH --job-name=beerpong-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=beerpong-merge-%j.out
set -euo pipefail
: "${OUT_DIR:=sweep-out}"
: "${BEERPONG:=beerpong}"
shards=("$OUT_DIR"/shard-*.jsonl)
"$BEERPONG" summarize "${shards[@]}" --json > "$OUT_DIR/summary.json"
"$BEERPONG" summarize "${shards[@]}" | tee "$OUT_DIR/summary.txt"
"$BEERPONG" report "${shards[@]}" --out "$OUT_DIR/report"
