#!/usr/bin/env bash
# Submits a simcar study to Slurm as a job array of N one-CPU parts and a merge job that starts
# when every part succeeded (docs/study.md).
# Usage: submit-study.sh STUDY.json OUT_DIR N [extra sbatch options, e.g. --partition=short]
# Environment: SIMCAR, the simcar program (default: simcar on PATH).
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 STUDY.json OUT_DIR N [sbatch options]" >&2; exit 2; }
study=$(realpath "$1") out=$(realpath -m "$2") n=$3
shift 3
here=$(dirname "$(realpath "$0")")
simcar=${SIMCAR:-$(command -v simcar || true)}
[[ -n "$simcar" ]] || { echo "simcar is not on PATH: set SIMCAR" >&2; exit 2; }
mkdir -p "$out/slurm-logs"
env="ALL,STUDY=$study,OUT=$out,SHARDS=$n,SIMCAR=$simcar"
array=$(sbatch --parsable --array=1-"$n" --export="$env" --output="$out/slurm-logs/part-%a.out" "$@" \
    "$here/study-array.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" --export="$env" --output="$out/slurm-logs/merge.out" "$@" \
    "$here/study-merge.sbatch")
echo "submitted the parts as job array $array and the merge as job ${merge%%;*}"
echo "results: $out/results.csv, $out/results.json, $out/report.html (when job ${merge%%;*} ends)"
