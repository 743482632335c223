#!/bin/bash
# Plan a catalog over a Slurm array job: each task plans one shard of the catalog (chosen by
# `pushplan batch` from the task's place in the array: SLURM_ARRAY_TASK_ID, _MIN, _STEP
# and _COUNT) into the shared
# output folder and writes its report there; `pushplan report OUTDIR` then merges the shard
# reports and checks that every part was planned exactly once.
#
#   sbatch --array=0-63 contrib/slurm/pushplan-batch.sbatch CATALOG OUTDIR [BATCH FLAGS...]
#   pushplan report OUTDIR
#
# CATALOG and OUTDIR must be on a file system that every node sees. The array must be a
# range, with or without a step (0-63, 1-64, 0-252:4), not a list with gaps. Set PUSHPLAN to the binary's path if it is not on
# the PATH of the compute nodes. A task exits 1 when some of its parts failed (see its
# report), so Slurm marks it FAILED; a rerun of the array skips the plans already current.
#SBATCH --job-name=pushplan-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=pushplan-batch-%A_%a.out
set -euo pipefail
if [ "$#" -lt 2 ]; then
    echo "usage: sbatch --array=0-N pushplan-batch.sbatch CATALOG OUTDIR [BATCH FLAGS...]" >&2
    exit 2
fi
catalog=$1
out=$2
shift 2
exec "${PUSHPLAN:-pushplan}" batch "$catalog" -o "$out" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
