#!/usr/bin/env bash
# kinsync-fw's command line: --help (exit 0, every option), bad options (exit 2, one line naming the
# option and value, before any CAN is touched), and a runtime error (exit 1) on this machine's kernel
# without CAN, or on a kernel with CAN (the rig's guest) for an interface that does not exist.
# Finds the binary under $BUILD (default build).
set -u
BIN=${BUILD:-build}/rel/firmware/port/posix/kinsync-fw
[ -x "$BIN" ] || { echo "FAIL: no $BIN (make)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0 checks=0

# expect RC TEXT ARGS...: exit status RC, stderr holding TEXT
expect() {
  local want=$1 text=$2 rc err
  shift 2
  checks=$((checks + 1))
  timeout 10 "$BIN" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  rc=$? err=$(<"$tmp/err")
  if [ "$rc" -ne "$want" ] || ! grep -qF -- "$text" <<<"$err"; then
    echo "FAIL: kinsync-fw $*: exit $rc (want $want), stderr: $err (want \"$text\")"
    fails=$((fails + 1))
  fi
}

expect 0 "" --help
grep -q -- "--silent-periods N" "$tmp/out" || { echo "FAIL: --help does not list --silent-periods"; fails=$((fails + 1)); }
grep -q -- "--pose-timeout MS" "$tmp/out" || { echo "FAIL: --help does not list --pose-timeout"; fails=$((fails + 1)); }
expect 2 "--can and --robot are required" --robot dual_arm_13
expect 2 "--can needs a value" --can
expect 2 "unknown robot 'foo'" --can can0 --robot foo
expect 2 "--rate takes a whole number of Hz from 1 to 1000, not '2000'" --can can0 --robot dual_arm_13 --rate 2000
expect 2 "--rate 30: the drives' interpolation period (0x60C2) cannot be 33333.3 us" --can can0 --robot dual_arm_13 --rate 30
for bad in 0 256 3x -1; do
  expect 2 "--silent-periods takes a whole number from 1 to 255, not '$bad'" --can can0 --robot dual_arm_13 --silent-periods "$bad"
done
for bad in 0 10001 2s; do
  expect 2 "--pose-timeout takes a whole number of ms from 1 to 10000, not '$bad'" --can can0 --robot dual_arm_13 --pose-timeout "$bad"
done
expect 2 "unknown option '--bogus'" --bogus 1
# good options get as far as the bus: no CAN in this kernel, or no such interface in one with CAN
if python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' 2>/dev/null; then
  expect 1 "no CAN interface 'ksfw-none0'" --can ksfw-none0 --robot dual_arm_13 --silent-periods 10 --pose-timeout 400
else
  expect 1 "this kernel has no CAN support; run inside the rig (make hil)" --can can0 --robot dual_arm_13 --silent-periods 10 --pose-timeout 400
fi
echo "test_cli (kinsync-fw): $((checks - fails)) of $checks checks passed"
[ $fails -eq 0 ]
