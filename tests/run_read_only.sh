#!/usr/bin/env bash
# An output folder that cannot be written: a read-only file system, a folder below it, and a
# regular file given as the folder all exit 6 (output error) with the system's reason, and
# leave nothing. Needs a read-only tmpfs (root, as in CI); where one cannot be mounted the test
# says so and passes.
set -u
simcar=$1
dir=$(mktemp -d)
trap 'umount "$dir/ro" 2>/dev/null; rm -rf "$dir"' EXIT
mkdir "$dir/ro"
if ! mount -t tmpfs -o ro,size=64k tmpfs "$dir/ro" 2>/dev/null; then
  echo "read-only test not run: cannot mount a tmpfs here"
  exit 0
fi
touch "$dir/file"
fail=0
for out in "$dir/ro" "$dir/ro/sub" "$dir/file" "$dir/file/sub"; do
  msg=$("$simcar" run --out "$out" --set track.perturbed_rail_lengths=1 2>&1 >/dev/null); rc=$?
  echo "--out $out: exit $rc: $msg"
  [[ $rc -eq 6 ]] || { echo "  expected exit 6"; fail=1; }
  grep -qE "Read-only file system|Not a directory" <<<"$msg" || { echo "  no system reason"; fail=1; }
done
[[ -z "$(ls -A "$dir/ro")" ]] || { echo "files were left on the read-only folder"; fail=1; }
exit $fail
