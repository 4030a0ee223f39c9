# Shared by the image_* scenarios: the MCU image (kinsync-stm32f405-qemu in qemu-system-arm on the
# host, tools/hil/run --image) is the firmware on the bus instead of the posix build. Its USART1 is
# the guest's $HIL_IMAGE_TTY: slcand makes it slcan0, cangw joins slcan0 and $CAN both ways, so the
# drives, the gateway and candump stay on $CAN. Its QEMU monitor is $HIL_IMAGE_MONITOR (reset),
# and all it prints is in $HIL_IMAGE_LOG. Sourced after rig_common.sh (or lcm_common.sh): replaces
# rig_fw_up and rig_fw_down.
[ -n "${HIL_IMAGE_TTY:-}" ] || hil_fail "no MCU image on this rig (tools/hil/run --image ELF; make hil gives it)"
IMAGE_FROM=0   # where this scenario's part of $HIL_IMAGE_LOG starts
# its control rate, from the line it printed when QEMU started it
IMAGE_RATE=$(tr '\r' '\n' <"$HIL_IMAGE_LOG" | grep -a -m1 -o ' at [0-9]* Hz$' | tr -dc 0-9)
[ -n "$IMAGE_RATE" ] || hil_fail "no control rate in the image's first lines ($HIL_IMAGE_LOG)"
hil_result image_rate_hz "$IMAGE_RATE"
RIG_LIMITS=image_task
RIG_RATE_HZ=$IMAGE_RATE   # rig_lcm_task scales the task's planner gain to it

# the image's lines since its reset in this scenario
image_lines() { tail -c +$((IMAGE_FROM + 1)) "$HIL_IMAGE_LOG" | tr '\r' '\n' | grep -a '^kinsync-stm32f405:'; }

# image_wait_line ERE S: waits up to S s (hil_scaled) for a line of the image matching ERE
image_wait_line() {
  local limit end
  limit=$(hil_scaled "$2") end=$((SECONDS + limit))
  while ((SECONDS < end)); do
    image_lines | grep -Eq "$1" && return 0
    sleep 0.2
  done
  echo "image_wait_line: no '$1' from the image in $limit s; last: $(image_lines | tail -n 2 | tr '\n' ';')"
  return 1
}

# image_reset: presses the board's reset (QEMU's system_reset) and waits for the boot line
image_reset() {
  IMAGE_FROM=$(stat -c %s "$HIL_IMAGE_LOG") || hil_fail "cannot read $HIL_IMAGE_LOG"
  # the guest set the monitor's tty up and reads its answers into image/monitor.log (guest.sh);
  # a first empty line ends whatever the monitor gathered before
  local answers=${HIL_IMAGE_LOG%/*}/monitor.log
  printf '\r' >"$HIL_IMAGE_MONITOR"
  sleep 0.2
  printf 'system_reset\r' >"$HIL_IMAGE_MONITOR"
  image_wait_line ': boot \(' 10 ||
    hil_fail "the image did not reboot on system_reset (its monitor said: $(tr -cd '[:print:]' <"$answers" | tail -c 200))"
  echo "ok: the image rebooted"
  hil_result image_boot "$(image_lines | grep -a ': boot (' | head -n 1)"
}

# image_bus_up: slcan0 on the image's line, joined to $CAN, then opened. The order matters: slcand
# attaches the line (slcan0 appears, down); cangw and the queue are set; only "ip link set up"
# (with a bit rate set, Linux's slcan then sends C, S8, O) opens the image's channel, so its first
# frames (NMT, SDO) find the whole path in place. slcand -o would open it before slcan0 is up.
image_bus_up() {
  # the serial line's bytes move in kernel workers (tty flip buffers to slcan, slcan's next chunk
  # to the UART): normal tasks, which the rig's real-time processes would starve. Above them all.
  local pid
  for pid in $(pgrep kworker); do chrt -f -p 65 "$pid" 2>/dev/null; done
  hil_start slcand slcand -F "${HIL_IMAGE_TTY#/dev/}" slcan0
  local i
  for ((i = 0; i < 50; i++)); do [ -e /sys/class/net/slcan0 ] && break; sleep 0.1; done
  hil_check "cangw $CAN -> slcan0" cangw -A -s "$CAN" -d slcan0
  hil_check "cangw slcan0 -> $CAN" cangw -A -s slcan0 -d "$CAN" -e
  # the drives answer each SYNC with 13 frames at once, and the line drains far slower than vcan0
  # fills: slcan0's default queue of 10 frames would drop some
  hil_check "slcan0 at 1 Mbit/s, queue 1000" ip link set slcan0 txqueuelen 1000 type can bitrate 1000000
  hil_check "slcan0 up (opens the image's channel)" ip link set slcan0 up
}

rig_fw_up() {
  # raw and without echo, before the reset: a cooked tty echoes what the image sends back to it,
  # and the image's first lines arrive when the tty is next opened
  hil_check "$HIL_IMAGE_TTY raw" stty -F "$HIL_IMAGE_TTY" raw -echo
  image_reset
  image_bus_up
  hil_check "image configured the drives (READY)" image_wait_line 'state (ready|run)' 60
}

# The frames each way (cangw's counters) and no posix firmware process show the image was the
# firmware on the bus; its lines go to $OUT/image.log; then the board is reset.
# frames cangw moved from interface $1 to $2
gateway_handled() { cangw -L 2>/dev/null | sed -n "s/.* -s $1 -d $2 .*# \([0-9]*\) handled.*/\1/p"; }

rig_fw_down() {
  hil_result image_frames_from "$(gateway_handled slcan0 "$CAN")"
  hil_result image_frames_to "$(gateway_handled "$CAN" slcan0)"
  hil_result posix_firmware_processes "$(pgrep -c -f port/posix/kinsync-fw)"
  hil_result image_slcan0 "$(ip -s link show slcan0 | tr -s ' \n' ' ')"
  cangw -F
  hil_stop slcand 5
  image_lines >"$OUT/image.log"
  hil_result image_status "$(grep -a ': state ' "$OUT/image.log" | tail -n 1)"
  hil_result image_line "$(grep -a ': slcan ' "$OUT/image.log" | tail -n 1)"
  hil_result image_stack "$(grep -a ': stack ' "$OUT/image.log" | tail -n 1)"
  # nobody reads its line now: a reset leaves the image waiting, silent, for the next scenario
  # (a USART write that nobody takes stops QEMU's CPU, and with it the next reset)
  printf 'system_reset\r' >"$HIL_IMAGE_MONITOR"
}
