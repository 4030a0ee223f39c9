#!/usr/bin/env bash
# Rig (c): as reach, with a burst of malformed frames mid-run (wrong lengths on drive ids, unknown
# ids, broken pose sequences): the firmware counts and drops them (FW_LOOP rx_dropped and
# poses_dropped) and the run goes on to the same final errors as reach.
# hil-timeout: 120
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/rig_common.sh"
set -u

# The burst as a candump file for canplayer: 3 x 100 frames.
burst=$OUT/burst.candump   # (not burst.log: hil_run burst writes that)
for i in $(seq 0 99); do
  printf '(0.000000) %s %03X#0102\n' "$CAN" $((0x180 + i % 13 + 1))          # TPDO1, 2 bytes instead of 6
  printf '(0.000000) %s %03X#0102030405060708\n' "$CAN" $((0x6F0 + i % 15))  # an id nobody uses
  printf '(0.000000) %s 690#%02X00000000000000\n' "$CAN" $((i % 256))        # LINK_POSE_X, the rest never comes
done >"$burst"
hil_result burst_frames "$(grep -c '#' "$burst")"

rig_start
sleep 3
hil_check "burst sent" hil_run burst canplayer -t -I "$burst"
rig_wait_errors 1e-4 40
rig_judge --max-pos-err 1e-3 --max-rot-err 0.01 --final-state run
dropped=$(sed -n 's/.*"rx_dropped": \([0-9]*\).*/\1/p' "$OUT/linksend.json")
poses_dropped=$(sed -n 's/.*"poses_dropped": \([0-9]*\).*/\1/p' "$OUT/linksend.json")
hil_check "firmware counted >= 200 malformed or unknown frames (got ${dropped:-none})" [ "${dropped:-0}" -ge 200 ]
hil_check "firmware dropped >= 100 broken poses (got ${poses_dropped:-none})" [ "${poses_dropped:-0}" -ge 100 ]
