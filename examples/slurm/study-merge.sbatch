#!/bin/bash
# Merges the parts of a simcar study run by study-array.sbatch: checks that every part is
# complete and was made from this study (its content hash), then writes OUT/results.csv,
# results.json and report.html as one process would. Submit it after the array:
#   sbatch --dependency=afterok:$array --export=ALL,STUDY=study.json,OUT=out/study study-merge.sbatch
# Exits 4 when the study has failed runs (like simcar study), 2 when a part is missing.
#SBATCH --job-name=simcar-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=simcar-merge-%j.out
set -euo pipefail
: "${STUDY:?set STUDY to the study file}" "${OUT:?set OUT to the output folder}"
exec "${SIMCAR:-simcar}" study "$STUDY" --out "$OUT" --merge
