#!/bin/bash
# One shard of an xcheck campaign per array task.
#   sbatch --array=0-15 deploy/slurm/sweep-array.sbatch SWEEP.toml OUT_ROOT
# Task K of N (N = the array's size) runs the cases with index ≡ K (mod N) into
# OUT_ROOT/shard-K; a rerun of a task resumes (finished cases are skipped).
#SBATCH --job-name=xcheck-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=xcheck-sweep-%A_%a.out
set -euo pipefail
sweep=${1:?usage: sbatch --array=0-(N-1) sweep-array.sbatch SWEEP.toml OUT_ROOT}
root=${2:?usage: sbatch --array=0-(N-1) sweep-array.sbatch SWEEP.toml OUT_ROOT}
xcheck=${XCHECK:-xcheck}
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
n=${SLURM_ARRAY_TASK_COUNT:?run this as a job array: sbatch --array=0-(N-1) ...}
set +e
"$xcheck" sweep "$sweep" --out "$root/shard-$k" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}"
code=$?
set -e
# 1 is a finding in some case (disagreement, contact, …), not a failed task; 2 (bad input)
# and 3 (a case's run failed, or the campaign did) fail it.
if [ "$code" -le 1 ]; then exit 0; fi
exit "$code"
