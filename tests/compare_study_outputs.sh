#!/usr/bin/env bash
# Compares two outputs of one study: results.csv and report.html byte for byte, results.json
# with its wall times (the only fields that differ between two processes) masked, every
# limit.json, and every run's summary.json with its wall time and its time stamp (written_utc)
# masked. Usage: compare_study_outputs.sh DIR_A DIR_B
set -euo pipefail
a=$1 b=$2
cmp "$a/results.csv" "$b/results.csv"
cmp "$a/report.html" "$b/report.html"
mask() { sed -E 's/"wall_time_s": [-0-9.eE+]+/"wall_time_s": "masked"/' "$1"; }
diff <(mask "$a/results.json") <(mask "$b/results.json") >/dev/null ||
  { echo "results.json differs beyond wall times"; diff <(mask "$a/results.json") <(mask "$b/results.json") | head; exit 1; }
masked=$(grep -c '"wall_time_s"' "$a/results.json" || true)
shopt -s nullglob
for f in "$a"/limits/*/limit.json; do cmp "$f" "$b/limits/$(basename "$(dirname "$f")")/limit.json"; done
stamp() { sed -E -e 's/"wall_time_s": [-0-9.eE+]+/"wall_time_s": "masked"/' \
                 -e 's/"written_utc": "[^"]*"/"written_utc": "masked"/' "$1"; }
summaries=0
for f in "$a"/runs/*/summary.json; do
  g="$b/runs/$(basename "$(dirname "$f")")/summary.json"
  diff <(stamp "$f") <(stamp "$g") >/dev/null ||
    { echo "$g differs beyond its wall time and time stamp"; diff <(stamp "$f") <(stamp "$g") | head; exit 1; }
  summaries=$((summaries + 1))
done
echo "identical: results.csv, report.html, every limit.json; results.json apart from $masked wall times;" \
     "$summaries summary.json apart from wall time and time stamp"
