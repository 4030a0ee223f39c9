# Shared by the dual_arm_13 rig scenarios: start the drives (at the carry task's start
# configuration) and the posix firmware, stream the carry task's initial poses with the host-link
# sender, judge the candump log with kinsync-buscheck. Sourced after tools/hil/lib.sh.
bin=$BUILD/rel
JOINTSIM=$bin/tools/jointsim/kinsync-jointsim
FW=$bin/firmware/port/posix/kinsync-fw
LINKSEND=$bin/tools/linksend/kinsync-linksend
BUSCHECK=$bin/tools/buscheck/kinsync-buscheck

# Real-time priorities, as on a real controller: the drives (hardware, in reality) above the
# firmware loop above the host side (sender, gateway, generator, logger), all above candump, so a
# busy TCG guest delays the loop least and never starves the pose stream.

# rig_drives START [JOINTSIM OPTION]...: dual_arm_13's drives, at joint positions START.
rig_drives() {
  local start=$1
  shift
  hil_start drives chrt -f 60 "$JOINTSIM" --can "$CAN" --robot dual_arm_13 --start "$start" "$@"
}

# A drive is silent after this many periods without its TPDO1 (the firmware's default is 3): the
# host can stop one of the guest's CPUs for up to about 50 ms (measured), and a stopped drive is
# then silent for the firmware on the other one. docs/rig.md.
SILENT_PERIODS=10
# Poses are stale after this long (the firmware's default is 200 ms): on these shared machines other
# tenants' load stalled the guest's gateway for 150 to 370 ms at a time while the generator kept
# publishing on time (docs/rig.md). A camera drop-out of 0.5 s still holds. The gateway gets it too
# (its --autostart waits for poses without longer gaps).
POSE_TIMEOUT_MS=400

RIG_LIMITS=task   # the group of tracking limits in tests/hil/lcm_limits.json (image_common.sh: image_task)
# The control rate of the firmware under test: the posix firmware's 100 Hz here; lcm_common.sh
# halves it (the guest's CPU), image_common.sh takes the image's.
RIG_RATE_HZ=100

# rig_fw: the posix firmware for dual_arm_13 at RIG_RATE_HZ.
rig_fw() {
  hil_start fw chrt -f 50 "$FW" --can "$CAN" --robot dual_arm_13 --rate "$RIG_RATE_HZ" \
    --silent-periods $SILENT_PERIODS --pose-timeout $POSE_TIMEOUT_MS
}

# rate_task FILE: the task FILE for a planner at RIG_RATE_HZ, written to $OUT/ under its name; prints
# that path. The planner gain firmware.mu acts per period and was set for 100 Hz: scaled by
# 100 / rate it keeps the same error time constant (0.5 s). No more poses than periods: the image's
# 10 Hz took a third of its 30 Hz poses, and the rest filled its serial line (docs/rig.md).
rate_task() {
  python3 - "$1" "$RIG_RATE_HZ" "$OUT/${1##*/}" <<'PY' || hil_fail "cannot write $1 for $RIG_RATE_HZ Hz"
import json, sys
src, rate, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
task = json.load(open(src))
task["firmware"]["mu"] = task["firmware"]["mu"] * 100 / rate
task["pose_rate"] = min(task["pose_rate"], rate)
json.dump(task, open(dst, "w"), indent=1)
print(dst)
PY
}

# The firmware under test, started once the drives run and stopped before them: the posix build
# here; tests/hil/image_common.sh redefines both for the MCU image.
rig_fw_up() {
  rig_fw
  hil_check "firmware configured the drives (READY)" hil_wait_log fw 'state ready' 30
}
rig_fw_down() { hil_running fw && hil_stop fw 5; }

# rig_start [JOINTSIM OPTION]...: drives, firmware, sender; returns once the planner runs.
rig_start() {
  local start
  start=$("$LINKSEND" --task carry --print-start) || hil_fail "linksend --print-start failed"
  rig_drives "$start" "$@"
  rig_fw_up
  hil_start sender chrt -f 40 "$LINKSEND" --can "$CAN" --task carry --duration 90 --results "$OUT/linksend.json"
  hil_check "planner running (RUN)" hil_wait_log sender 'state run' 20
}

# rig_wait_errors BOUND S: waits (up to S s) until the firmware reports every EE's weighted error
# norm below BOUND (the sender prints them each second); the judgement is buscheck's, not this.
rig_wait_errors() {
  local bound=$1 limit=$2 i
  for ((i = 0; i < limit; i++)); do
    tail -n1 "$(hil_log sender)" | awk -v b="$bound" '/state run .* errors/ {
        ok = NF > 8; for (k = 9; k <= NF; k++) if ($k + 0 >= b) ok = 0; exit !ok } { exit 1 }' && return 0
    sleep 1
  done
  echo "rig_wait_errors: errors not below $bound after $limit s: $(tail -n1 "$(hil_log sender)")"
  return 0
}

# rig_judge [BUSCHECK OPTION]...: stops the firmware (while poses still flow), the sender and the
# drives, then checks the log; records the sender's and buscheck's results.
rig_judge() {
  rig_fw_down
  hil_stop sender 5
  hil_stop drives 5
  [ -s "$OUT/linksend.json" ] && hil_result linksend "$(cat "$OUT/linksend.json")"
  sleep 0.5   # candump writes the last frames
  "$BUSCHECK" --log "$CANDUMP" --task carry --out "$OUT/buscheck.json" "$@" >"$OUT/buscheck.log" 2>&1
  local rc=$?
  [ -s "$OUT/buscheck.json" ] && hil_result bus "$(cat "$OUT/buscheck.json")"
  [ $rc -eq 0 ] || hil_fail "buscheck: $(grep FAIL "$OUT/buscheck.log" | head -3 | tr '\n' ';')"
  echo "ok: buscheck"
}
