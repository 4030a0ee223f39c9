#!/usr/bin/env bash
# make demo: the carry task end to end on the rig -- kinsync-vision on its synthetic camera (or,
# with DEMO_POSES=taskgen, the task generator) -> LCM -> gateway -> CAN -> firmware -> simulated
# drives, everything logged by kinsync-lcmrec -- then the report from that log. Runs directly on
# vcan0 where this machine has SocketCAN and a vcan0; else in the rig's QEMU guest (tools/hil/run).
# Opens nothing: prints the report's path.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD:-build}
out=$build/demo
report=$build/report/rig
t0=$(date +%s)
case ${DEMO_POSES:-vision} in
  vision) scenario=vision_carry what="kinsync-vision's synthetic camera" ;;
  taskgen) scenario=lcm_carry what="the task generator" ;;
  *) echo "demo: DEMO_POSES=$DEMO_POSES: the poses come from 'vision' (the default) or 'taskgen'" >&2; exit 2 ;;
esac

has_vcan() {
  /usr/bin/python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' 2>/dev/null &&
    ip link show vcan0 >/dev/null 2>&1
}

if has_vcan; then
  echo "demo: SocketCAN and vcan0 on this machine: the carry task on vcan0, poses from $what (about 40 s)"
  ip route show dev lo 2>/dev/null | grep -q '^224.0.0.0/4' || {
    echo "demo: LCM needs a multicast route on lo: ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo" >&2
    exit 1
  }
  dir=$out/$scenario
  rm -rf "$dir" && mkdir -p "$dir"
  candump -L vcan0 >"$dir/candump.log" &
  dump=$!
  trap 'kill $dump 2>/dev/null' EXIT
  env OUT="$dir" CAN=vcan0 CANDUMP="$dir/candump.log" REPO="$PWD" BUILD="$build" HIL_SCENARIO=$scenario \
    bash "tests/hil/$scenario.sh" 2>&1 | sed 's/^/  /'
else
  echo "demo: no SocketCAN here: booting the rig's QEMU guest for the carry task, poses from $what (about 2 min)"
  tools/hil/run --build "$build" --out "$out" "$scenario"
fi
echo "demo: report from $out/$scenario/run.lcmlog"
/usr/bin/python3 tools/report/rig_report.py "$out/$scenario/run.lcmlog" "$report" --build "$build" \
  --title "kinsync demo: the carry task on the rig (dual_arm_13, 50 Hz, poses from $what)"
echo "demo: done in $(( $(date +%s) - t0 )) s; open $report/index.html (numbers: $report/summary.json)"
