#!/usr/bin/env bash
# The fault sweep (docs/firmware.md, "The fault sweep on the rig"): the carry task on the LCM chain (task generator
# -> LCM -> gateway -> CAN -> firmware -> drives) with every fault of the sweep injected twice at seeded
# random instants of the motion, one at a time, each followed by its documented recovery. Passes when
# every injection gave its hold (or the gateway's refusal) within its bound with the reason on LCM,
# RUN came back after the recovery, no other hold happened and every command stayed within the joint
# limits (tests/hil/sweep_judge.py on the LCM and candump logs, kinsync-buscheck).
# hil-timeout: 330
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/lcm_common.sh"
. "$REPO/tests/hil/sweep_faults.sh"
set -u
SWEEP_PER_KIND=2      # 10 kinds: 20 injections, about 90 s of the motion (the CI budget: docs/rig.md)
SWEEP_REACH_S=5       # static poses before the motion: the reach need not converge for this
SWEEP_SETTLE_S=0.3    # RUN before the next injection's random gap starts
# no injection starts later than this after the motion's start, so that the teardown and the judge fit
# in the scenario's limit on a slow guest (the judge then reports what is missing); scaled like the limit,
# by the guest's speed: a guest 1.7x slower than usual took 8-10 s an injection where 4 is usual
SWEEP_BUDGET_S=$(hil_scaled 220)
SWEEP_SEED=$(od -An -N2 -tu2 /dev/urandom | tr -d ' ')   # a fresh schedule each run; results: seed, schedule
VENV_PYTHON=${KS_VENV:-$HOME/.cache/kinsync/venv}/bin/python   # the PyPI lcm module (docs/lcm.md)

sweep_schedule "$SWEEP_SEED" "$SWEEP_PER_KIND"
hil_result seed "$SWEEP_SEED"
hil_result schedule "[$(printf '"%s",' "${SCHEDULE[@]}" | sed 's/,$//')]"

# the operator: COMMANDs and the bad poses (an LCM publisher: on their CPU, below them); first, so that
# Python loads while the firmware configures the drives
SWEEP_ACTIONS=$HIL_LOGS/operator.fifo
mkfifo "$SWEEP_ACTIONS" || hil_fail "cannot make $SWEEP_ACTIONS"
hil_start operator taskset -c "$LCM_CPU" chrt -f 43 "$VENV_PYTHON" "$REPO/tests/hil/sweep_operator.py" \
  --actions "$SWEEP_ACTIONS" --build "$BUILD"

SWEEP_TASK=$(rate_task "$REPO/host/tasks/carry.json") || exit 1
# a regular file jointsim follows as it grows, in the guest's tmpfs: on 9p its 100 ms polls of the file
# saw a line 0.5 to 2 s after it was written on a busy host (drives.log lists every action applied)
SWEEP_CONTROL=$HIL_LOGS/drives.ctl
: >"$SWEEP_CONTROL"
rig_lcm_up "$SWEEP_TASK" --control "$SWEEP_CONTROL"
hil_check "operator up" hil_wait_log operator ' ready$' 60

poses_from_taskgen "$SWEEP_TASK" "$SWEEP_REACH_S" 600
hil_check "planner running (RUN)" sweep_wait run 30
sleep "$SWEEP_REACH_S"   # the motion starts SWEEP_REACH_S after the generator's first pose
t_motion=$EPOCHREALTIME
hil_result motion_start "$t_motion"

: >"$OUT/sweep.tsv"
SWEEP_INDEX=0
for entry in "${SCHEDULE[@]}"; do
  IFS=: read -r kind node gap_ms <<<"$entry"
  SWEEP_INDEX=$((SWEEP_INDEX + 1))
  if awk -v a="$t_motion" -v b="$EPOCHREALTIME" -v l=$SWEEP_BUDGET_S 'BEGIN { exit !(b - a > l) }'; then
    echo "sweep: $SWEEP_BUDGET_S s of the motion used up before #$SWEEP_INDEX; the sweep stops here"
    break
  fi
  sleep "$(awk -v g="$gap_ms" -v s="$SWEEP_SETTLE_S" 'BEGIN { print s + g / 1000 }')"
  if ! sweep_wait run 0; then   # a hold nobody injected (the judge names it): no injection into it
    echo "sweep: the firmware is not running before #$SWEEP_INDEX; the sweep stops here"
    break
  fi
  T_INJECT=$EPOCHREALTIME
  echo "sweep #$SWEEP_INDEX $kind node $node at" \
    "$(awk -v a="$t_motion" -v b="$T_INJECT" 'BEGIN { printf "%.2f", b - a }') s"
  "inject_$kind" "$node"
  "recover_$kind" "$node"
  code=0
  [ "$kind" = emcy ] && code=$((SWEEP_EMCY_CODE))
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$SWEEP_INDEX" "$kind" "$node" "$code" "$T_INJECT" "$T_RECOVER" \
    >>"$OUT/sweep.tsv"
  if ! sweep_wait run $SWEEP_RUN_WAIT_S "$T_RECOVER"; then
    echo "sweep #$SWEEP_INDEX $kind: no RUN after its recovery; the sweep stops here"
    break
  fi
done
t_end=$EPOCHREALTIME
hil_result sweep_s "$(awk -v a="$t_motion" -v b="$t_end" 'BEGIN { printf "%.1f", b - a }')"

sweep_act quit
hil_wait operator 5
rig_lcm_down carry
python3 "$REPO/tests/hil/sweep_judge.py" --record "$OUT/sweep.tsv" --candump "$CANDUMP" --lcmlog "$OUT/run.lcmlog" \
  --repo "$REPO" --build "$BUILD" --rate "$RIG_RATE_HZ" --silent-periods "$SILENT_PERIODS" \
  --pose-timeout "$POSE_TIMEOUT_MS" --min-injections $((SWEEP_PER_KIND * ${#SWEEP_KINDS[@]})) \
  --json "$OUT/fault_sweep.json" >"$OUT/judge.log" 2>&1
rc=$?
[ -s "$OUT/fault_sweep.json" ] && hil_result sweep "$(cat "$OUT/fault_sweep.json")"
# the reason: the judge's FAIL lines, else its last line (a traceback ends with its error)
why=$(grep FAIL "$OUT/judge.log" | head -3 | tr '\n' ';')
[ $rc -eq 0 ] || hil_fail "sweep_judge: ${why:-$(tail -1 "$OUT/judge.log")}"
echo "ok: sweep_judge"
