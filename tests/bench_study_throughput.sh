#!/usr/bin/env bash
# The study throughput benchmark (docs/performance.md, "Study throughput"): a generated study of
# N short runs (one rail length of lead-in, one perturbed: about 2 s simulated each), run with
# --jobs 1 and 2; prints runs per second per core and the study process's peak memory (max RSS,
# /usr/bin/time), then the cost of a part's planning (--shard 1/10 of the largest) and of the merge.
# Not in CTest (minutes); usage: bench_study_throughput.sh SIMCAR WORK_DIR [N ...] (default 100 1000)
set -euo pipefail
simcar=$(realpath "$1") work=$(realpath -m "$2")
shift 2
sizes=("${@:-100}")
[[ $# -gt 0 ]] || sizes=(100 1000)
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
gen() {  # a grid of n runs: n/10 curvatures x 10 speeds
  local n=$1 curves="" speeds=""
  for ((i = 0; i < n / 10; i++)); do curves+="${curves:+, }$(awk -v i="$i" -v m=$((n / 10)) 'BEGIN{printf "%.6g", 1 + 11 * i / m}')"; done
  for s in 10 11 12 13 14 15 16 17 18 19; do speeds+="${speeds:+, }$s"; done
  cat <<JSON
{"name": "bench-$n", "set": {"track.perturbed_rail_lengths": 1, "track.lead_in_rail_lengths": 1},
 "grids": [{"id": "g", "scenario": "$src/examples/scenarios/report/sample.json",
            "vary": {"track.curve_deg": [$curves], "speed_mph": [$speeds]}}]}
JSON
}
printf "%8s %5s %9s %12s %14s %12s\n" runs jobs wall_s runs/s/core cpu_s_per_run max_rss_MB
for n in "${sizes[@]}"; do
  gen "$n" >"$work/study-$n.json"
  for jobs in 1 2; do
    rm -rf "$work/out-$n-$jobs"
    /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$simcar" study "$work/study-$n.json" --out "$work/out-$n-$jobs" \
      --jobs "$jobs" >/dev/null
    read -r wall user sys rss <"$work/time"
    awk -v n="$n" -v j="$jobs" -v w="$wall" -v u="$user" -v s="$sys" -v r="$rss" \
      'BEGIN{printf "%8d %5d %9.1f %12.2f %14.3f %12.0f\n", n, j, w, n / w / j, (u + s) / n, r / 1024}'
  done
done
n=${sizes[-1]}
/usr/bin/time -f "%e %M" -o "$work/time" "$simcar" study "$work/study-$n.json" --out "$work/parts-$n" --shard 1/10 --jobs 1 >/dev/null
echo "part 1 of 10 of $n runs: $(cat "$work/time") (wall s, max RSS kB)"
for k in 2 3 4 5 6 7 8 9 10; do "$simcar" study "$work/study-$n.json" --out "$work/parts-$n" --shard $k/10 --jobs 2 >/dev/null; done
/usr/bin/time -f "%e %M" -o "$work/time" "$simcar" study "$work/study-$n.json" --out "$work/parts-$n" --merge >/dev/null
echo "merge of 10 parts, $n runs: $(cat "$work/time") (wall s, max RSS kB)"
bash "$src/tests/compare_study_outputs.sh" "$work/out-$n-2" "$work/parts-$n"
