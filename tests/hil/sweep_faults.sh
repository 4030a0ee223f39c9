# The fault sweep's faults (tests/hil/fault_sweep.sh): the schedule, and for each kind of fault its
# injection and its documented recovery (docs/firmware.md, "The fault sweep on the rig"). Sourced after
# lcm_common.sh. Every injection and recovery instant is CLOCK_REALTIME ($EPOCHREALTIME), the clock of
# candump's and the LCM log's timestamps, so tests/hil/sweep_judge.py can place them in both logs.
SWEEP_KINDS=(drive_silent heartbeat_lost emcy drive_fault stale_poses nonfinite_pose jumping_pose host_link_lost
             gateway_killed vision_killed)
SWEEP_EMCY_CODE=0x2310   # "current, device output side" (CiA 301): a warning, the drive keeps running
SWEEP_NODES=13           # dual_arm_13's drives
SWEEP_HOLD_WAIT_S=3      # generous: every documented bound is under 0.5 s at 50 Hz
SWEEP_RUN_WAIT_S=8       # RUN again after the recovery (a restarted gateway loads in the guest first)

# sweep_schedule SEED PER_KIND: SCHEDULE (kind:node:gap_ms words, in order) for PER_KIND injections of
# every kind, shuffled; node 1..13 for the drive faults (0 for the others), gap 300..1500 ms of RUN
# before the injection. Bash's RANDOM seeded with SEED repeats its sequence.
sweep_schedule() {
  local per=$2 kinds=() i j k tmp
  RANDOM=$1
  for k in "${SWEEP_KINDS[@]}"; do for ((i = 0; i < per; i++)); do kinds+=("$k"); done; done
  for ((i = ${#kinds[@]} - 1; i > 0; i--)); do   # Fisher-Yates
    j=$((RANDOM % (i + 1)))
    tmp=${kinds[i]} kinds[i]=${kinds[j]} kinds[j]=$tmp
  done
  SCHEDULE=()
  for k in "${kinds[@]}"; do
    local node=0
    case $k in drive_silent | heartbeat_lost | emcy | drive_fault) node=$((1 + RANDOM % SWEEP_NODES)) ;; esac
    SCHEDULE+=("$k:$node:$((300 + RANDOM % 1201))")
  done
}

# Waits count time, not rounds: in a busy guest a round's fork and sleep can take many times its 50 ms.
sweep_deadline() { SWEEP_DEADLINE=$(( ${EPOCHREALTIME/./} + $(hil_scaled "$1") * 1000000 )); }   # whole s, hil_scaled
sweep_in_time() { [ "${EPOCHREALTIME/./}" -lt "$SWEEP_DEADLINE" ]; }

# The firmware's state from its newest FW_STATUS on the bus (candump's log, read from its end): SWEEP_FW
# (state name) and SWEEP_FW_T (the frame's time). On the bus, not on LCM: the gateway may be the fault.
SWEEP_STATES=(boot configure enable ready run hold fault)
sweep_state() {
  local line data
  line=$(tail -n 100 "$CANDUMP" | grep ' 6A0#' | tail -n 1)
  SWEEP_FW=none SWEEP_FW_T=0
  [ -n "$line" ] || return 0
  data=${line##*#}
  SWEEP_FW=${SWEEP_STATES[16#${data:0:2}]:-unknown}
  SWEEP_FW_T=${line:1:17}
}

# sweep_wait STATE S [AFTER]: waits up to S s until the firmware's state is STATE (in a FW_STATUS later
# than the instant AFTER, CLOCK_REALTIME s, when given).
sweep_wait() {
  local want=$1 after=${3:-0}
  sweep_deadline "$2"
  while :; do
    sweep_state
    [ "$SWEEP_FW" = "$want" ] && [ "${SWEEP_FW_T/./}" -gt "${after/./}" ] && return 0
    sweep_in_time || break
    sleep 0.05
  done
  echo "sweep_wait: no '$want' after $(hil_scaled "$2") s (last FW_STATUS: $SWEEP_FW at $SWEEP_FW_T)"
  return 1
}

sweep_act() { echo "$*" >"$SWEEP_ACTIONS"; }     # an action for the operator (sweep_operator.py)
sweep_drive() { echo "$*" >>"$SWEEP_CONTROL"; }   # an action for jointsim (its --control file)

# sweep_drive_applied ACTION BEFORE: waits (up to 2 s) until jointsim's log shows ACTION applied more
# than BEFORE times (it polls its control file every 100 ms).
sweep_drive_applied() {
  sweep_deadline 2
  while sweep_in_time; do
    [ "$(grep -c "control: $1\$" "$(hil_log drives)")" -gt "$2" ] && return 0
    sleep 0.05
  done
  echo "sweep_drive_applied: jointsim did not apply '$1'"
  return 1
}

# sweep_restore NODE: jointsim's restore, applied; then a heartbeat period and a few control periods for
# the drive's next heartbeat and TPDO1s.
sweep_restore() {
  local n
  n=$(grep -c "control: restore $1\$" "$(hil_log drives)")
  sweep_drive "restore $1"
  sweep_drive_applied "restore $1" "$n"
  sleep 0.3
}

# sweep_start_after S: S s more, then the operator's start: the recovery's last step (T_RECOVER).
sweep_start_after() {
  sleep "$1"
  T_RECOVER=$EPOCHREALTIME
  sweep_act command start
}
# sweep_resume PROC: SIGCONT to a stopped PROC: the recovery (T_RECOVER); RUN comes back by itself.
sweep_resume() {
  T_RECOVER=$EPOCHREALTIME
  hil_signal "$1" CONT
}
sweep_held() { sweep_wait hold $SWEEP_HOLD_WAIT_S "$T_INJECT"; }

# inject_KIND NODE: the fault (at T_INJECT); recover_KIND NODE: waits for its hold and does the documented
# recovery, setting T_RECOVER to the instant of its last step (the start, the SIGCONT, the restart).
inject_drive_silent() { sweep_drive "silence $1"; }
recover_drive_silent() { sweep_held; sweep_restore "$1"; sweep_start_after 0; }
inject_heartbeat_lost() { sweep_drive "noheartbeat $1"; }
recover_heartbeat_lost() { recover_drive_silent "$1"; }
inject_emcy() { sweep_drive "emcy $1 $SWEEP_EMCY_CODE"; }
recover_emcy() { sweep_held; sweep_restore "$1"; sweep_act command fault_reset; sweep_start_after 0.2; }
inject_drive_fault() { sweep_drive "fault $1"; }
# the fault reset's 0x0080 edge, then the CiA 402 walk back to Operation Enabled: about 5 periods
recover_drive_fault() { sweep_held; sweep_act command fault_reset; sweep_start_after 0.3; }
inject_stale_poses() { hil_signal "$POSE_PROC" STOP; }
recover_stale_poses() { sweep_held; sweep_resume "$POSE_PROC"; }
inject_nonfinite_pose() { sweep_act pose not_finite; }
recover_nonfinite_pose() {   # nothing to recover: the gateway refuses it; watch the firmware stay in RUN
  T_RECOVER=$EPOCHREALTIME
  sleep 1
}
inject_jumping_pose() { sweep_act pose jump "$(hil_pid "$POSE_PROC")"; }
# two poses of the source after the jump: consistent again
recover_jumping_pose() { sweep_held; sweep_start_after 0.2; }
inject_host_link_lost() { hil_signal "$GATEWAY_PROC" STOP; }
recover_host_link_lost() { sweep_held; sweep_resume "$GATEWAY_PROC"; }
inject_gateway_killed() { hil_signal "$GATEWAY_PROC" KILL; hil_wait "$GATEWAY_PROC" 5; }
recover_gateway_killed() {
  sweep_held
  T_RECOVER=$EPOCHREALTIME
  rig_gateway "gateway.$SWEEP_INDEX" "$SWEEP_TASK"
}
inject_vision_killed() { hil_signal "$POSE_PROC" KILL; hil_wait "$POSE_PROC" 5; }
recover_vision_killed() {   # the pose source again: its task time starts over (carry is periodic, 5 s)
  sweep_held
  T_RECOVER=$EPOCHREALTIME
  poses_from_taskgen "$SWEEP_TASK" 0 600 "taskgen.$SWEEP_INDEX"
}
