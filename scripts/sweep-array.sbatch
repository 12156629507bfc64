#!/bin/bash
# A Slurm job array that runs one sweep in shards: task K of N runs the runs with
# index % N == K and writes $OUT/sweep-shard-K-of-N.json. Merge when all tasks are done:
#   qsls sweep-merge "$OUT"
# Submit (the array size is the shard count):
#   OUT=/shared/sweep-100k sbatch --array=0-99 scripts/sweep-array.sbatch
# A task that is preempted or cancelled (SIGTERM) keeps every run it finished in
# $OUT/sweep-shard-K-of-N.runs.jsonl; --resume makes a re-submitted or requeued task fly only
# the rest (and a task whose shard is complete fly nothing).
#SBATCH --job-name=qsls-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=qsls-sweep-%A_%a.log
set -euo pipefail
: "${QSLS:=qsls}"                        # the qsls binary (on every node)
: "${OUT:?set OUT to a folder every node can write}"
: "${SCENARIO:=sim-lissajous}"
: "${RUNS:=100000}"
: "${SEED:=1}"
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT name this task's shard
"$QSLS" sweep "$SCENARIO" --runs "$RUNS" --seed "$SEED" ${SWEEP_ARGS:-} --shard-from-env --resume --out "$OUT"
