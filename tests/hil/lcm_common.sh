# Shared by the LCM rig scenarios lcm_<task>.sh: task generator -> LCM -> gateway -> CAN -> posix
# firmware -> simulated drives for dual_arm_13, kinsync-lcmrec recording everything. Sourced after
# tools/hil/lib.sh. Judged by tests/hil/lcm_judge.py from the LCM log and kinsync-buscheck from the
# candump log; the limits per task are in tests/hil/lcm_limits.json (derivation: docs/rig.md).
. "$REPO/tests/hil/rig_common.sh"
REACH_S=15   # static poses first: the reach to the initial grasp
JUDGE_ARGS=()
# 50 Hz, not 100: the LCM chain at 100 Hz kept the guest's two CPUs ~80 % busy (firmware, drives,
# gateway and recorder 40, 40, 40 and 25 % of a CPU), and with the host's steal time the gateway
# fell up to 0.6 s behind; at 50 Hz about half that (docs/rig.md)
RIG_RATE_HZ=50
# the CPU of the LCM publishers (see rig_lcm_task): not CPU 0, which takes the serial ports'
# interrupts (the console, the image's line): in image_carry its ksoftirqd used 24 s of 140 s,
# CPU 1's none, and the gateway pinned to CPU 0 fell up to 2.4 s behind
LCM_CPU=1

task_field() {   # task_field FILE KEY: a top-level field of a task file, numbers joined by commas
  python3 -c 'import json, sys; v = json.load(open(sys.argv[1]))[sys.argv[2]]
print(",".join(repr(float(x)) for x in v) if isinstance(v, list) else v)' "$1" "$2"
}

# The pose source: POSE_SOURCE names a function FILE REACH DURATION that starts it (hil_start) and
# sets POSE_PROC to its name; the task generator by default (a fourth argument: the name to start it as,
# for a second one).
# The generator would outlive the run by 60 s: the firmware is stopped while poses still flow (the
# image's teardown, which resets it only after reading its counters and lines, once took 13 s).
poses_from_taskgen() {
  POSE_PROC=${4:-taskgen}
  hil_start "$POSE_PROC" taskset -c "$LCM_CPU" chrt -f 47 "$bin/host/taskgen/kinsync-taskgen" --task "$1" --hold "$2" \
    --duration "$(awk -v d="$3" 'BEGIN { print d + 60 }')"
}

# rig_gateway NAME FILE: the gateway for task FILE, started as NAME (GATEWAY_PROC), before the firmware:
# no backlog of firmware frames, so no burst of LCM messages. LCM publishers stay on one CPU (taskset):
# loopback delivers a datagram through the sending CPU's queue, so a publisher that migrates between
# CPUs can have its messages logged out of order.
rig_gateway() {
  GATEWAY_PROC=$1
  hil_start "$GATEWAY_PROC" taskset -c "$LCM_CPU" chrt -f 45 "$bin/host/gateway/kinsync-gateway" --can "$CAN" --robot dual_arm_13 \
    --task "$2" --autostart --pose-timeout "$POSE_TIMEOUT_MS"
  hil_check "gateway up" hil_wait_log "$GATEWAY_PROC" 'waiting for FW_STATUS' 20
}

# rig_lcm_up FILE [JOINTSIM OPTION]...: the recorder, the drives at FILE's start configuration, the
# gateway and the firmware (READY); the pose source is the caller's. Real-time priorities as in
# rig_common.sh: drives, firmware, then the generator (light, 30 Hz, the head of the chain: below the
# gateway it starved on a loaded host, gaps of 184 ms, stale poses), the gateway, then the logger (LCM
# drops what a subscriber has not taken once 30 messages wait: a starved logger would lose messages;
# above the gateway it took 40 % of the gateway's CPU, and the gateway fell 1.5 s behind on a loaded
# host; kinsync-lcmrec, not lcm-logger: that one lets LCM queue only 30 messages for it, lost when its
# CPU stopped ~90 ms). The log goes to the guest's tmpfs while it runs (as candump's does).
rig_lcm_up() {
  local file=$1 start
  shift
  start=$(task_field "$file" start) || hil_fail "cannot read the start configuration of $file"
  LCMLOG=${CANDUMP%/*}/$HIL_SCENARIO.lcmlog
  hil_start logger chrt -f 44 "$bin/tools/lcmrec/kinsync-lcmrec" "$LCMLOG"
  rig_drives "$start" "$@"
  rig_gateway gateway "$file"
  rig_fw_up
}

# rig_lcm_down TASK: stops the firmware first (while poses still flow, so it never holds on a stale
# target), then the pose source, the gateway, the drives and the recorder; the LCM log to $OUT/run.lcmlog
# and kinsync-buscheck's verdict on the candump log (result bus).
rig_lcm_down() {
  rig_fw_down
  hil_stop "$POSE_PROC" 5
  hil_result pose_source_last_lines "$(tail -n 2 "$(hil_log "$POSE_PROC")" | tr "\n" ";")"
  hil_stop "$GATEWAY_PROC" 5
  hil_stop drives 5
  sleep 0.5   # the logger writes the last messages
  hil_stop logger 5
  mv "$LCMLOG" "$OUT/run.lcmlog" || hil_fail "no LCM log written"
  "$BUSCHECK" --log "$CANDUMP" --task "$1" --out "$OUT/buscheck.json" >"$OUT/buscheck.log" 2>&1
  local bus=$?
  [ -s "$OUT/buscheck.json" ] && hil_result bus "$(cat "$OUT/buscheck.json")"
  [ $bus -eq 0 ] || hil_fail "buscheck: $(grep FAIL "$OUT/buscheck.log" | head -3 | tr '\n' ';')"
}

# rig_lcm_task TASK [FILE]: runs host/tasks/TASK.json (or FILE, a variant of it) end to end, its
# planner gain scaled to RIG_RATE_HZ (rate_task), and judges it as TASK (limits RIG_LIMITS, extra
# judge options in the array JUDGE_ARGS).
rig_lcm_task() {
  local task=$1 file duration
  file=$(rate_task "${2:-$REPO/host/tasks/$1.json}") || exit 1
  duration=$(task_field "$file" duration) || hil_fail "cannot read the duration of $file"
  rig_lcm_up "$file"
  local run_s
  run_s=$(awk -v r="$REACH_S" -v d="$duration" 'BEGIN { print r + d + 0.5 }')
  "${POSE_SOURCE:-poses_from_taskgen}" "$file" "$REACH_S" "$duration"
  sleep "$run_s"
  rig_lcm_down "$task"
  python3 "$REPO/tests/hil/lcm_judge.py" "$OUT/run.lcmlog" "$task" --build "$BUILD" --json "$OUT/lcm.json" \
    --limits "$RIG_LIMITS" "${JUDGE_ARGS[@]}" \
    >"$OUT/judge.log" 2>&1
  local rc=$?
  [ -s "$OUT/lcm.json" ] && hil_result lcm "$(cat "$OUT/lcm.json")"
  [ $rc -eq 0 ] || hil_fail "lcm_judge: $(grep FAIL "$OUT/judge.log" | head -3 | tr '\n' ';')"
  echo "ok: lcm_judge"
}
