#!/usr/bin/env bash
# A study killed halfway (SIGKILL) and resumed gives the same results.csv as one run straight
# through. Usage: run_study_kill.sh SIMCAR STUDY.json WORK_DIR
set -euo pipefail
simcar=$1 study=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$simcar" study "$study" --out "$work/straight" --jobs 2 >/dev/null || true
"$simcar" study "$study" --out "$work/killed" --jobs 1 >/dev/null 2>&1 &
pid=$!
# killed as soon as its first run is written (a fixed delay kills a fast build after the end)
count() { (find "$work/killed/runs" -name summary.json 2>/dev/null || true) | wc -l; }
for _ in $(seq 3000); do [[ $(count) -ge 1 ]] && break; sleep 0.01; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
finished=$(count)
echo "killed with $finished runs finished"
[[ -f "$work/killed/results.csv" ]] && { echo "a killed study must not leave results.csv"; exit 1; }
"$simcar" study "$study" --out "$work/killed" --jobs 2 --resume >/dev/null || true
cmp "$work/straight/results.csv" "$work/killed/results.csv"
cmp "$work/straight/limits/gauge-10deg-min565/limit.json" "$work/killed/limits/gauge-10deg-min565/limit.json"
leftovers=$(find "$work/killed" -name '*.tmp' | wc -l)
[[ "$leftovers" -eq 0 ]] || { echo "temporary files left after the resume: $leftovers"; exit 1; }
echo "resumed: results.csv identical to the uninterrupted study"
