#!/usr/bin/env bash
# kinsync-jointsim's command line: --help (exit 0, every option and action), bad options (exit 2, a message
# naming the option, before any CAN is touched), runtime errors (exit 1): a kernel without CAN (this
# machine: socket(AF_CAN) fails, and the message must say so) or, on a kernel with CAN (the rig's guest),
# an interface that does not exist; a failed start leaves the --log file as it was. Finds the binary
# under $BUILD (default build).
set -u
BIN=${BUILD:-build}/rel/tools/jointsim/kinsync-jointsim
PROG=kinsync-jointsim
ROBOT=dual_arm_13 # 13 joints
[ -x "$BIN" ] || { echo "FAIL: no $BIN (make jointsim)"; exit 1; }
command -v python3 >/dev/null || { echo "FAIL: python3 is needed to find out whether the kernel has CAN"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
checks=0

fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# run ARGS...: sets rc, out (stdout), err (stderr); never more than 10 s
run() {
  timeout 10 "$BIN" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  rc=$?
  out=$(<"$tmp/out")
  err=$(<"$tmp/err")
}

has() { grep -qF -- "$2" <<<"$1"; }

# expect RC TEXT ARGS...: exit status RC, nothing on stdout, stderr "kinsync-jointsim: error: ..." holding
# TEXT; after a usage error (2) also the pointer to --help, after a runtime error (1) not
expect() {
  local want=$1 text=$2
  shift 2
  checks=$((checks + 1))
  run "$@"
  local what="$PROG $*"
  [ "$rc" -eq "$want" ] || { fail "$what: exit $rc, want $want (stderr: $err)"; return; }
  [ -z "$out" ] || fail "$what: stdout not empty: $out"
  has "$err" "$PROG: error: " || fail "$what: no '$PROG: error:' in: $err"
  has "$err" "$text" || fail "$what: message does not say \"$text\": $err"
  if [ "$want" -eq 2 ]; then
    has "$err" "--help lists the options" || fail "$what: no pointer to --help: $err"
  else
    has "$err" "--help lists the options" && fail "$what: a runtime error points to --help: $err"
  fi
}

# ---- --help -------------------------------------------------------------------------------------------
run --help
checks=$((checks + 1))
[ "$rc" -eq 0 ] || fail "--help: exit $rc"
[ -z "$err" ] || fail "--help: stderr not empty: $err"
has "$out" "usage: $PROG --can IF --robot NAME [options]" || fail "--help: no usage line"
for opt in --can --robot --nodes --tau --start --control --inject --seed --log --help; do
  grep -qE -- "^  $opt( |$)" <<<"$out" || fail "--help does not list $opt"
done
has "$out" "Exit status: 0" || fail "--help does not give the exit statuses"
# the actions listed under "Actions" are exactly those the parser knows (its unknown-command message lists them)
help_actions=$(sed -n '/^Actions/,/^$/p' <<<"$out" | sed -n 's/^  \([a-z][a-z]*\) .*/\1/p' | sort -u | tr '\n' ' ')
run --inject '1:nosuch 1'
known=$(sed -n "s/.*unknown command 'nosuch' (\(.*\)).*/\1/p" <<<"$err" | tr -d ',' | tr ' ' '\n' | sort -u | tr '\n' ' ')
checks=$((checks + 1))
[ -n "$help_actions" ] && [ "$help_actions" = "$known" ] ||
  fail "actions in --help '$help_actions' are not those the parser knows '$known'"
[ "$(wc -w <<<"$help_actions")" -eq 9 ] || fail "--help lists $(wc -w <<<"$help_actions") actions, want 9"

# ---- bad options: exit 2, the option named ------------------------------------------------------------
expect 2 "unknown option '--bogus'" --bogus
expect 2 "unknown option '-x'" -x
expect 2 "unknown option '-x'" --can vcan0 -xy # a group: not the word before it
expect 2 "unknown option '-h'" -h
expect 2 "option --help takes no value" --help=3
expect 2 "option --can needs a value" --robot "$ROBOT" --can
expect 2 "option --nodes needs a value" --can vcan0 --robot "$ROBOT" --nodes
expect 2 "--nodes '0' is not an integer in 1..24" --can vcan0 --robot "$ROBOT" --nodes 0
expect 2 "--nodes '25'" --can vcan0 --robot "$ROBOT" --nodes 25
expect 2 "--nodes '3x'" --can vcan0 --robot "$ROBOT" --nodes 3x
expect 2 "--nodes 14: robot $ROBOT has 13 joints" --can vcan0 --robot "$ROBOT" --nodes 14
expect 2 "--tau '-1' is not a time constant in 0..10 s" --can vcan0 --robot "$ROBOT" --tau -1
expect 2 "--tau 'fast'" --can vcan0 --robot "$ROBOT" --tau fast
expect 2 "--tau '11'" --can vcan0 --robot "$ROBOT" --tau 11
expect 2 "--tau 'nan'" --can vcan0 --robot "$ROBOT" --tau nan
expect 2 "--seed '-1'" --can vcan0 --robot "$ROBOT" --seed -1
expect 2 "--seed '4294967296'" --can vcan0 --robot "$ROBOT" --seed 4294967296
expect 2 "--start '0,x': 'x' is not a number" --can vcan0 --robot "$ROBOT" --start 0,x
expect 2 "--start '0;1': values are separated by commas" --can vcan0 --robot "$ROBOT" --start '0;1'
expect 2 "--start has 2 values for 13 drives" --can vcan0 --robot "$ROBOT" --start 0,0
expect 2 "--start has 13 values for 2 drives" --can vcan0 --robot "$ROBOT" --nodes 2 --start 0,0,0,0,0,0,0,0,0,0,0,0,0
expect 2 "inject '2.5' is not T:ACTION" --can vcan0 --robot "$ROBOT" --inject 2.5
expect 2 "inject '1:silence 99': node '99' is not 1..24 or all" --can vcan0 --robot "$ROBOT" --inject '1:silence 99'
expect 2 "inject '1:drop 2': drop fraction '2' is not a number in 0..1" --can vcan0 --robot "$ROBOT" --inject '1:drop 2'
expect 2 "unknown command 'dance'" --can vcan0 --robot "$ROBOT" --inject '1:dance'
expect 2 "--inject: node 3 does not exist (drives are 1..2)" --can vcan0 --robot "$ROBOT" --nodes 2 --inject '1:fault 3'
expect 2 "--can IF is required" --robot "$ROBOT"
expect 2 "--robot NAME is required" --can vcan0
expect 2 "unknown robot 'nosuch'" --can vcan0 --robot nosuch
has "$err" "robots: dual_arm_13 three_arm_15" || fail "unknown robot: the robots are not listed: $err"
expect 2 "unexpected argument 'extra'" --can vcan0 --robot "$ROBOT" extra
injects=()
for i in $(seq 65); do injects+=(--inject "$i:status"); done
expect 2 "more than 64 --inject actions" --can vcan0 --robot "$ROBOT" "${injects[@]}"

# ---- runtime errors: exit 1 ---------------------------------------------------------------------------
expect 1 "cannot write the log '$tmp/no/such/dir/js.log'" --can vcan0 --robot "$ROBOT" --log "$tmp/no/such/dir/js.log"
if python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()' 2>/dev/null; then
  echo "this kernel has CAN: checking a missing interface"
  expect 1 "no CAN interface 'ksjs-none0'" --can ksjs-none0 --robot "$ROBOT"
  expect 1 "ip link add dev ksjs-none0 type vcan" --can ksjs-none0 --robot "$ROBOT"
  expect 1 "interface name 'ksjs-a-very-long-name0' is longer than 15 characters" --can ksjs-a-very-long-name0 --robot "$ROBOT"
  expect 1 "no CAN interface 'ksjs-none0'" --can ksjs-none0 --robot "$ROBOT" --control "$tmp/ctl"
else
  echo "this kernel has no CAN (socket(AF_CAN) fails): checking that the message says so"
  expect 1 "cannot open a CAN socket for 'vcan0'" --can vcan0 --robot "$ROBOT"
  expect 1 "this kernel has no CAN support" --can vcan0 --robot "$ROBOT"
  expect 1 "run inside the rig (make hil)" --can vcan0 --robot "$ROBOT"
  expect 1 "this kernel has no CAN support" --can ksjs-none0 --robot "$ROBOT" --nodes 2 --tau 0 --seed 3
  expect 1 "this kernel has no CAN support" --can vcan0 --robot "$ROBOT" --control "$tmp/ctl"
fi
# it stopped before the control FIFO, so none is left behind
[ -e "$tmp/ctl" ] && fail "a failed start left the control FIFO $tmp/ctl"
# a log file named with --log gets the message on stderr all the same
expect 1 "CAN" --can ksjs-none0 --robot "$ROBOT" --log "$tmp/js.log"
# the log is created only once the bus is open: a failed start neither creates it nor truncates an
# earlier one (it did truncate it)
[ -e "$tmp/js.log" ] && fail "a failed start created the log $tmp/js.log"
echo "an earlier run's log" >"$tmp/earlier.log"
expect 1 "CAN" --can ksjs-none0 --robot "$ROBOT" --log "$tmp/earlier.log"
[ "$(cat "$tmp/earlier.log")" = "an earlier run's log" ] || fail "a failed start changed the earlier log: $(cat "$tmp/earlier.log")"
# a log that cannot be written is still refused before the bus is opened, and left as it was
expect 1 "cannot write the log '$tmp': Is a directory" --can ksjs-none0 --robot "$ROBOT" --log "$tmp"
expect 1 "cannot write the log '': No such file or directory" --can ksjs-none0 --robot "$ROBOT" --log ''

echo "$checks checks, $fails failed"
[ "$fails" -eq 0 ]
