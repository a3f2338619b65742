#!/usr/bin/env bash
# A run on a full disk: the error names the file and the system's reason (exit 6) as soon as a
# write fails, and no result file is left, not a time series beside an old summary. Needs a
# small tmpfs (root, as in CI); where one cannot be mounted the test says so and passes.
set -u
simcar=$1
dir=$(mktemp -d)
trap 'umount "$dir" 2>/dev/null; rmdir "$dir"' EXIT
if ! mount -t tmpfs -o size=300k tmpfs "$dir" 2>/dev/null; then
  echo "full-disk test not run: cannot mount a tmpfs here"
  exit 0
fi
mkdir "$dir/run"
echo '{"stale": true}' > "$dir/run/summary.json"   # a previous run's summary
out=$("$simcar" run --out "$dir/run" 2>&1 >/dev/null); rc=$?
echo "$out"
[[ $rc -eq 6 ]] || { echo "exit $rc, expected 6"; exit 1; }
grep -q "No space left on device" <<<"$out" || { echo "no system reason in the message"; exit 1; }
[[ ! -e "$dir/run/timeseries.csv" && ! -e "$dir/run/timeseries.csv.tmp" ]] || { echo "a time series was left"; exit 1; }
grep -q stale "$dir/run/summary.json" || { echo "the previous summary was replaced by a partial one"; exit 1; }
echo "full disk: exit 6, nothing new left"
# The same in HDF5: HDF5 keeps a file whose close failed open, and its clean-up at exit crashed
# on it (SIGSEGV, exit 139, after the error was printed). simcar leaves that file's memory inside
# HDF5 to the process's end (closing it again crashes, io/hdf5.cpp), about 1.3 MB once on a full
# disk, which LeakSanitizer reports in the sanitizer build: leak detection is off for this run
mkdir "$dir/h5"
out=$(ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$simcar" run --format hdf5 --out "$dir/h5" 2>&1 >/dev/null); rc=$?
echo "$out"
[[ $rc -eq 6 ]] || { echo "hdf5: exit $rc, expected 6"; exit 1; }
[[ -z "$(ls -A "$dir/h5")" ]] || { echo "hdf5: files were left: $(ls -A "$dir/h5")"; exit 1; }
echo "full disk, hdf5: exit 6, nothing left"
