#!/usr/bin/env bash
# Compares two outputs of one study: results.csv and report.html byte for byte, results.json
# with its wall times (the only fields that differ between two processes) masked, and every
# limit.json. Usage: compare_study_outputs.sh DIR_A DIR_B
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
echo "identical: results.csv, report.html, every limit.json; results.json apart from $masked wall times"
