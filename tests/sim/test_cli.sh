#!/usr/bin/env bash
# kinsync-sim's command line: --help (exit 0), task files it refuses (exit 2, nothing written).
# Finds the binary under $BUILD (default build).
set -u
cd "$(dirname "$0")/../.." || exit 1
SIM=${BUILD:-build}/rel/tools/sim/kinsync-sim
[ -x "$SIM" ] || { echo "FAIL: no $SIM (make $SIM)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
checks=0
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
QUICK=(--scenario three_arm_reach --combination subbase) # 400 periods, a few hundredths of a second

# expect RC TEXT ARGS...: kinsync-sim ARGS exits RC (within 60 s) with TEXT on stderr and no "results in" on stdout
expect() {
  local want=$1 text=$2
  shift 2
  checks=$((checks + 1))
  timeout 60 "$SIM" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  local rc=$?
  [ "$rc" -eq "$want" ] || { fail "kinsync-sim $*: exit $rc, want $want: $(cat "$tmp/err")"; return; }
  grep -qF -- "$text" "$tmp/err" || fail "kinsync-sim $*: stderr does not say \"$text\": $(cat "$tmp/err")"
  grep -qF "results in" "$tmp/out" && fail "kinsync-sim $*: said 'results in' although it failed"
}

# ---- --help and a run that works --------------------------------------------------------------------
checks=$((checks + 1))
"$SIM" --help >"$tmp/out" 2>&1 || fail "--help: exit $?"
grep -qF "at most 10000000 periods" "$tmp/out" || fail "--help does not give the task-phase limit"
checks=$((checks + 1))
if "$SIM" "${QUICK[@]}" --out "$tmp/ok" >"$tmp/out" 2>"$tmp/err" && grep -qF "results in $tmp/ok/results.json" "$tmp/out" &&
   python3 -c 'import json, sys; assert json.load(open(sys.argv[1]))[0]["metrics"]["periods"] == 400' "$tmp/ok/results.json"; then :
else fail "a quick run: $(cat "$tmp/out" "$tmp/err")"; fi

# ---- task durations: the period count overflowed an int and nothing was simulated, exit 0 ------------
# task FILE SED: host/tasks/carry.json edited by SED, as FILE
task() { sed "$2" host/tasks/carry.json >"$tmp/$1"; }
task long.json 's/"duration": 10.0/"duration": 2e8/'
expect 2 "long.json: duration: expected at most 10000000 periods of sim.dt 0.05 s, got 200000000 s, 3999999941 periods" \
  --task "$tmp/long.json" --out "$tmp/long"
[ -e "$tmp/long" ] && fail "a refused task wrote $tmp/long"
# one period over the limit: 500000 s / 0.05 s + 1 (period 0)
task edge.json 's/"duration": 10.0/"duration": 500000/'
expect 2 "got 500000 s, 10000001 periods" --task "$tmp/edge.json" --out "$tmp/edge"
task tiny_dt.json 's/"dt": 0.05/"dt": 1e-30/'
expect 2 "duration: expected at most 10000000 periods of sim.dt 1e-30 s, got 10 s" --task "$tmp/tiny_dt.json" --out "$tmp/tiny"

echo "$checks checks, $fails failed"
[ "$fails" -eq 0 ]
