#!/usr/bin/env bash
# Runs INSIDE the rig's QEMU guest (started by tools/hil/run, never by hand).
#
#   guest.sh OUT REPO BUILD NAME:TIMEOUT_S...
#
# Sets up CAN and the LCM route once, then runs each scenario
# tests/hil/NAME.sh on a fresh vcan0 with candump logging it. Everything the
# host needs goes into OUT (the --rwdir shared with the host): per scenario
# OUT/NAME/{candump.log,scenario.log,status} plus whatever the scenario writes.
# The console only carries "hil:" progress lines, which the host parses:
#   hil: guest up
#   hil: setup failed: WHY
#   hil: begin N/M NAME
#   hil: end NAME rc=R [timed out]
set -u
out=$1 repo=$2 build=$3; shift 3
total=$#
say() { echo "hil: $*"; }
ms() { echo $(( $(date +%s%N) / 1000000 )); }   # guest clock, milliseconds

say "guest up"
exec </dev/null

# --- once per boot: CAN modules, the LCM multicast route on lo -------------
setup_log=$out/guest-setup.log
setup() {
  command -v pgrep >/dev/null || { echo "no pgrep (package procps; make deps installs it)"; return 1; }
  modprobe -a vcan can-raw slcan can-gw || return 1
  ip link set lo multicast on || return 1
  ip route add 224.0.0.0/4 dev lo || return 1
  # large socket buffers: LCM over UDP (publishers' bursts, lcm-logger, gateway) rides out a busy guest
  local k v
  # and a deep per-CPU input queue: every CAN frame and LCM datagram passes through it
  for k in rmem_max:16777216 rmem_default:8388608 wmem_max:16777216 wmem_default:8388608 \
           netdev_max_backlog:10000; do
    v=${k#*:}; echo "$v" >"/proc/sys/net/core/${k%:*}" || return 1
  done
  # frame delivery the sender's context could not finish runs in ksoftirqd, a normal task: above
  # every real-time rig process, or a busy guest delays the drives' SYNC by milliseconds
  local pid
  for pid in $(pgrep ksoftirqd); do chrt -f -p 70 "$pid" || return 1; done
  # the MCU image's QEMU monitor (tools/hil/image.py): raw, without echo, and read for the whole
  # boot into its log, so no scenario meets an echo loop or a tty full of unread answers
  if [ -n "${HIL_IMAGE_MONITOR:-}" ]; then
    # the image's line is a virtio console (hvc0)
    modprobe virtio_console 2>/dev/null
    local i
    for ((i = 0; i < 50; i++)); do [ -e "$HIL_IMAGE_TTY" ] && break; sleep 0.1; done
    [ -e "$HIL_IMAGE_TTY" ] || { echo "no $HIL_IMAGE_TTY for the MCU image (virtio_console)"; return 1; }
    stty -F "$HIL_IMAGE_MONITOR" raw -echo || return 1
    cat "$HIL_IMAGE_MONITOR" >"${HIL_IMAGE_LOG%/*}/monitor.log" 2>&1 &
  fi
  ip route show dev lo
}
if ! setup >"$setup_log" 2>&1; then
  say "setup failed: $(tail -n1 "$setup_log")"
  exit 3
fi

# The guest's speed against the machine the rig's limits were set on (HIL_REF_LOOP_MS: the median of
# three runs of speed_loop there, idle): every "up to S s" wait and every scenario limit is multiplied
# by HIL_SLOW_PM / 1000, between 1 and 3. CI machines ran the same rig up to 1.8x slower; what a
# scenario asserts is counted in control periods and frames, not in seconds, and does not scale.
HIL_REF_LOOP_MS=${HIL_REF_LOOP_MS:-700}
speed_loop() { local i t=$(ms); for ((i = 0; i < 20000; i++)); do :; done; echo $(( $(ms) - t )); }
loops=$( { speed_loop; speed_loop; speed_loop; } | sort -n | tr '\n' ' ')
loop_ms=$(echo "$loops" | awk '{ print $2 }')
HIL_SLOW_PM=$(( loop_ms * 1000 / HIL_REF_LOOP_MS ))
(( HIL_SLOW_PM < 1000 )) && HIL_SLOW_PM=1000
(( HIL_SLOW_PM > 3000 )) && HIL_SLOW_PM=3000
say "guest speed: loop ${loops% } ms, reference $HIL_REF_LOOP_MS ms: limits x$((HIL_SLOW_PM / 1000)).$(printf %03d $((HIL_SLOW_PM % 1000)))"

# What the guest's network stack dropped so far: packets of a full per-CPU input queue (CAN frames
# and LCM datagrams alike), UDP datagrams of a full socket buffer, UDP input errors.
net_drops() {
  local backlog=0 dropped
  while read -r _ dropped _; do backlog=$((backlog + 16#$dropped)); done </proc/net/softnet_stat
  awk -v b=$backlog '/^Udp:/ && ++n == 2 { print "backlog " b ", udp rcvbuf " $6 ", udp in errors " $4 }' /proc/net/snmp
}

# A fresh vcan0 per scenario, so no state (queues, filters, receivers) leaks.
fresh_vcan() {
  ip link del vcan0 2>/dev/null
  ip link add vcan0 type vcan && ip link set up vcan0
}

# Waits until candump's raw socket is bound to vcan0 (up to 5 s), so that no
# frame the scenario sends first is missed.
wait_candump_bound() {
  local i
  for i in $(seq 50); do
    grep -qs ' vcan0 ' /proc/net/can/rcvlist_all && return 0
    sleep 0.1
  done
  return 1
}

dump_dir=/run/kinsync-hil   # tmpfs (virtme-init mounts one on /run)
mkdir -p "$dump_dir"
n=0 failed=0
for spec in "$@"; do
  name=${spec%:*} limit=$(( (${spec##*:} * HIL_SLOW_PM + 999) / 1000 ))
  n=$((n + 1))
  dir=$out/$name
  mkdir -p "$dir"
  say "begin $n/$total $name"
  start=$(ms)
  rc=0 timed_out=0 note=""

  drops_before=$(net_drops)
  if ! fresh_vcan >"$dir/rig.log" 2>&1; then
    rc=90 note="could not create vcan0"
  else
    # candump writes into the guest's tmpfs (a 9p write per line would load the guest and drop
    # frames; a large socket buffer too) and the log is copied out when the scenario ends.
    candump=$dump_dir/$name.log
    stdbuf -oL candump -L -r 4194304 vcan0 >"$candump" 2>"$dir/candump.err" &
    dump=$!
    wait_candump_bound || note="candump not bound to vcan0 after 5 s"

    # The scenario runs in its own process group (timeout makes itself the
    # group leader), so everything it started can be ended afterwards.
    (cd "$repo" && exec env OUT="$dir" CAN=vcan0 CANDUMP="$candump" REPO="$repo" BUILD="$build" \
        HIL_SCENARIO="$name" HIL_TIMEOUT="$limit" HIL_SLOW_PM="$HIL_SLOW_PM" \
        timeout -k 5 "$limit" bash "$repo/tests/hil/$name.sh") \
      >"$dir/scenario.log" 2>&1 &
    pid=$!
    wait $pid; rc=$?
    elapsed=$(( $(ms) - start ))
    if { [ $rc -eq 124 ] || [ $rc -eq 137 ]; } && [ $elapsed -ge $((limit * 1000)) ]; then
      timed_out=1
    fi
    # Whatever the scenario left running: TERM, then KILL.
    kill -TERM -- -$pid 2>/dev/null && sleep 0.5
    kill -KILL -- -$pid 2>/dev/null
    kill -TERM $dump 2>/dev/null; wait $dump 2>/dev/null
    cp "$candump" "$dir/candump.log" && rm -f "$candump"
    [ -s "$dir/candump.err" ] || rm -f "$dir/candump.err"
  fi
  echo "network drops (totals since boot) before: $drops_before; after: $(net_drops)" >>"$dir/rig.log"

  duration_ms=$(( $(ms) - start ))
  {
    echo "exit_status=$rc"
    echo "timed_out=$timed_out"
    echo "timeout_s=$limit"
    echo "guest_duration_ms=$duration_ms"
    echo "note=$note"
  } >"$dir/status"
  [ $rc -eq 0 ] || failed=$((failed + 1))
  say "end $name rc=$rc$([ $timed_out -eq 1 ] && echo " timed out")"
done
sync
[ $failed -eq 0 ]
