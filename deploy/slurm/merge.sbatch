#!/bin/bash
# Joins the shard folders of a finished array into OUT_ROOT/merged.
#   sbatch --dependency=afterok:ARRAY_JOB_ID deploy/slurm/merge.sbatch OUT_ROOT
#SBATCH --job-name=xcheck-merge
#SBATCH --time=00:30:00
#SBATCH --output=xcheck-merge-%j.out
set -euo pipefail
root=${1:?usage: sbatch merge.sbatch OUT_ROOT}
xcheck=${XCHECK:-xcheck}
set +e
"$xcheck" sweep merge "$root"/shard-* --out "$root/merged"
code=$?
set -e
# 1 is a finding, a finished merge; 2 and 3 (a failed case, missing cases) fail it.
if [ "$code" -le 1 ]; then exit 0; fi
exit "$code"
