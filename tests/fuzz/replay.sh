#!/usr/bin/env bash
# Replays every crash reproducer kept under tests/fuzz/regressions/NAME/ through harness NAME, for each
# NAME given; fails if any of them fails (crashes, breaks an invariant, or is missing its harness).
set -u
build=${BUILD:-build}
rc=0 total=0
for name in "$@"; do
  files=(tests/fuzz/regressions/"$name"/*)
  [ -e "${files[0]}" ] || continue
  bin=$build/fuzz/bin/fuzz_$name
  if ! out=$("$bin" "${files[@]}" 2>&1); then
    echo "$out" | tail -n 40
    echo "replay $name: FAILED"
    rc=1
  fi
  echo "replay $name: ${#files[@]} reproducers"
  total=$((total + ${#files[@]}))
done
echo "replay: $total reproducers of $# harnesses"
exit $rc
