#!/usr/bin/env bash
# kinsync-sim's command line and outputs: --help (exit 0), bad options and task files (exit 2, nothing
# written), outputs that cannot be written (exit 1, the file named, no partial file, no "results in").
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
grep -qF "Exit status: 0" "$tmp/out" || fail "--help does not give the exit statuses"
grep -qF "at most 10000000 periods" "$tmp/out" || fail "--help does not give the task-phase limit"
checks=$((checks + 1))
if "$SIM" "${QUICK[@]}" --out "$tmp/ok" >"$tmp/out" 2>"$tmp/err" && grep -qF "results in $tmp/ok/results.json" "$tmp/out" &&
   python3 -c 'import json, sys; assert json.load(open(sys.argv[1]))[0]["metrics"]["periods"] == 400' "$tmp/ok/results.json"; then :
else fail "a quick run: $(cat "$tmp/out" "$tmp/err")"; fi

# ---- bad options: exit 2 ------------------------------------------------------------------------------
for tau in 0 -1 abc 5s 1e999 nan 11 ''; do
  expect 2 "--tau '$tau' is not a time constant in (0, 10] s" "${QUICK[@]}" --joints lag --tau "$tau" --out "$tmp/tau"
done
[ -e "$tmp/tau" ] && fail "a bad --tau wrote $tmp/tau"
for jm in fast ideal-slow-arm lag-slow; do
  expect 2 "--joints takes ideal, lag, csp, lag-slow-arm or csp-slow-arm, not '$jm'" --joints "$jm"
done
expect 2 "--motion takes triangle, minjerk or cosine, not 'sine'" --motion sine
for v in -1 abc 101 nan ''; do
  expect 2 "--speed-limit '$v' is not a joint speed in [0, 100] rad/s" --speed-limit "$v"
done
# a variant's outputs are named after what differs from the defaults
checks=$((checks + 1))
if "$SIM" --scenario pliers --combination sync --joints csp-slow-arm --motion minjerk --out "$tmp/v" >"$tmp/out" 2>"$tmp/err" &&
   [ -s "$tmp/v/pliers/sync-csp-slow-arm+minjerk/log.csv" ] &&
   python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))[0]; assert (r["joints"], r["motion"]) == ("csp-slow-arm", "minjerk")' \
     "$tmp/v/results-csp-slow-arm+minjerk.json"; then :
else fail "a variant's outputs: $(cat "$tmp/out" "$tmp/err")"; fi

# ---- task durations (2e8 s overflowed an int: nothing was simulated, and the exit status was 0) ------
# task FILE SED: host/tasks/carry.json edited by SED, as FILE
task() { sed "$2" host/tasks/carry.json >"$tmp/$1"; }
task long.json 's/"duration": 10.0/"duration": 2e8/'
# refused by the task-file reader already (a duration is at most 1e7 s, docs/tasks.md); the simulator's
# own period limit is checked by the two cases below
expect 2 "long.json: duration: expected a task duration in (0, 1e7] (s), got 200000000" \
  --task "$tmp/long.json" --out "$tmp/long"
[ -e "$tmp/long" ] && fail "a refused task wrote $tmp/long"
# one period over the limit: 500000 s / 0.05 s + 1 (period 0)
task edge.json 's/"duration": 10.0/"duration": 500000/'
expect 2 "got 500000 s, 10000001 periods" --task "$tmp/edge.json" --out "$tmp/edge"
task tiny_dt.json 's/"dt": 0.05/"dt": 1e-30/'
expect 2 "duration: expected at most 10000000 periods of sim.dt 1e-30 s, got 10 s" --task "$tmp/tiny_dt.json" --out "$tmp/tiny"

# ---- outputs that cannot be written: exit 1 -----------------------------------------------------------
# --out below a regular file: an uncaught filesystem_error aborted (exit 134)
touch "$tmp/file"
expect 1 "cannot create the directory $tmp/file/sub/three_arm_reach/subbase: Not a directory" "${QUICK[@]}" --out "$tmp/file/sub"
# results.json that cannot be written (a directory): it printed "results in" and exited 0
mkdir -p "$tmp/res/results.json"
expect 1 "cannot write $tmp/res/results.json: Is a directory" "${QUICK[@]}" --out "$tmp/res"
# a log.csv cut short by a full disk (a 100 KiB file size limit; ignoring SIGXFSZ, write() says EFBIG) is removed
checks=$((checks + 1))
bash -c 'ulimit -f 100; trap "" XFSZ; exec "$@"' - "$SIM" "${QUICK[@]}" --out "$tmp/full" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || fail "log.csv over the size limit: exit $rc, want 1: $(cat "$tmp/err")"
grep -qF "cannot write $tmp/full/three_arm_reach/subbase/log.csv (removed): File too large" "$tmp/err" ||
  fail "log.csv over the size limit: $(cat "$tmp/err")"
[ -e "$tmp/full/three_arm_reach/subbase/log.csv" ] && fail "the partial log.csv is left"
[ -e "$tmp/full/results.json" ] && fail "results.json written after a failed log.csv"
# the standard output
checks=$((checks + 1))
"$SIM" "${QUICK[@]}" --out "$tmp/stdout" >/dev/full 2>"$tmp/err"
rc=$?
[ "$rc" -eq 1 ] && grep -qF "cannot write the standard output: No space left on device" "$tmp/err" ||
  fail "standard output on /dev/full: exit $rc: $(cat "$tmp/err")"

echo "$checks checks, $fails failed"
[ "$fails" -eq 0 ]
