#!/usr/bin/env bash
# A study run as 3 parts (--shard K/3, two at a time, into one folder) and merged (--merge) gives
# results.csv, report.html and every limit.json byte for byte as one process, and results.json
# apart from its wall times; the merge refuses while a part is missing or was made from another
# study; a part resumed reuses every run of its own.
# Usage: run_study_shards.sh SIMCAR STUDY.json WORK_DIR SOURCE_DIR
set -euo pipefail
simcar=$1 study=$2 work=$3 src=$4
rm -rf "$work" && mkdir -p "$work"
"$simcar" study "$study" --out "$work/single" --jobs 2 >/dev/null || [[ $? -eq 4 ]]  # one run fails to load

# the merge before any part, and with part 3 missing
rc=0; "$simcar" study "$study" --out "$work/parts" --merge >/dev/null 2>"$work/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "has no manifest.json" "$work/err" || { echo "merge with no parts: rc $rc"; cat "$work/err"; exit 1; }
"$simcar" study "$study" --out "$work/parts" --shard 1/3 --jobs 1 >"$work/part1.out" &
"$simcar" study "$study" --out "$work/parts" --shard 2/3 --jobs 1 >"$work/part2.out"
wait $!
grep -q "part 1 of 3" "$work/part1.out" && grep -q "part 2 of 3" "$work/part2.out"
rc=0; "$simcar" study "$study" --out "$work/parts" --merge >/dev/null 2>"$work/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "shards/3.*part 3 has no manifest.json" "$work/err" ||
  { echo "merge with part 3 missing: rc $rc"; cat "$work/err"; exit 1; }
[[ ! -e "$work/parts/results.csv" ]] || { echo "a refused merge wrote results.csv"; exit 1; }
"$simcar" study "$study" --out "$work/parts" --shard 3/3 --jobs 2 >"$work/part3.out"
for k in 1 2 3; do sed -n "s/^  part/part/p" "$work/part$k.out"; done

# every item in exactly one part
ids=$(cat "$work"/parts/shards/*/manifest.json | tr -d ' \n' | grep -o '\["[^"]*","[0-9a-f]*"\]' | cut -d'"' -f2 | sort)
[[ -z "$(uniq -d <<<"$ids")" ]] || { echo "an item is in two parts: $(uniq -d <<<"$ids")"; exit 1; }
expected=$(($(grep -c '"id": "' "$work/single/results.json")))  # runs, limit searches and sweeps
[[ $(wc -l <<<"$ids") -eq $expected ]] || { echo "the parts hold $(wc -l <<<"$ids") items, the study $expected"; exit 1; }

rc=0; "$simcar" study "$study" --out "$work/parts" --merge >"$work/merge.out" || rc=$?
[[ $rc -eq 4 ]] || { echo "the merge exited $rc, not 4 (one run fails)"; exit 1; }
grep -q "merged 3 parts" "$work/merge.out"
bash "$src/tests/compare_study_outputs.sh" "$work/single" "$work/parts"

# a part resumed reuses all of its runs; the merge still equals the single process
"$simcar" study "$study" --out "$work/parts" --shard 2/3 --jobs 2 --resume >"$work/resume.out"
grep -E "reused ([0-9]+) of \1 runs, ([0-9]+) of \2 limit searches and ([0-9]+) of \3 sweeps" "$work/resume.out" ||
  { echo "the resumed part did not reuse everything:"; cat "$work/resume.out"; exit 1; }

# a part made from another study (the study file changed: absolute scenario paths, another
# tolerance) is refused by the merge
mkdir -p "$work/changed"
sed -e "s|\.\./\.\./examples/|$(realpath "$src")/examples/|g" -e 's/"tol": 0.5/"tol": 0.4/' "$study" >"$work/changed/study.json"
rc=0; "$simcar" study "$work/changed/study.json" --out "$work/parts" --merge >/dev/null 2>"$work/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "made from another study" "$work/err" ||
  { echo "merge of another study: rc $rc"; cat "$work/err"; exit 1; }
echo "shards: 3 parts merged equal one process; merge refuses missing parts and another study's"
