#!/bin/bash
# A simcar study as a Slurm job array: array task K runs part K of N of the study on one CPU
# (docs/study.md). Submit it with submit-study.sh, or by hand:
#   array=$(sbatch --parsable --array=1-64 --export=ALL,STUDY=study.json,OUT=out/study study-array.sbatch)
#   sbatch --dependency=afterok:$array --export=ALL,STUDY=study.json,OUT=out/study study-merge.sbatch
# The array must be 1-N (N, the number of parts, is the array's highest task id unless SHARDS is
# set). A task that is requeued or resubmitted reuses the runs it finished (--resume checks each
# run's inputs hash).
#SBATCH --job-name=simcar-study
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=simcar-study-%A_%a.out
set -euo pipefail
: "${STUDY:?set STUDY to the study file}" "${OUT:?set OUT to the output folder}"
shards=${SHARDS:-${SLURM_ARRAY_TASK_MAX:?submit with --array=1-N}}
exec "${SIMCAR:-simcar}" study "$STUDY" --out "$OUT" --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
