#!/usr/bin/env bash
# Runs each argument as one test command; prints every failure's output and a closing tally.
set -u
pass=0; fail=0; failed=()
log=$(mktemp); trap 'rm -f "$log"' EXIT
for t in "$@"; do
  start=$(date +%s%N)
  if $t >"$log" 2>&1; then
    pass=$((pass + 1)); status=ok
  else
    fail=$((fail + 1)); failed+=("$t"); status=FAIL
    cat "$log"
  fi
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  printf '%-4s %-60s %5d.%01ds\n' "$status" "$t" $((ms / 1000)) $((ms % 1000 / 100))
done
[ $fail -gt 0 ] && printf 'failed: %s\n' "${failed[@]}"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
