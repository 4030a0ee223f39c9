#!/usr/bin/env bash
# The MCU image's loop watchdog in the rig: with the drives configured (READY), the host sends
# LINK_COMMAND watchdog_test; the image stops its main loop, its loop watchdog resets it within
# 200 ms, the next boot reports the cause and where the loop stood, and the image configures the
# drives again (READY) with nothing from the host but the bus itself.
# hil-timeout: 120
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/rig_common.sh"
. "$REPO/tests/hil/image_common.sh"
set -u
start=$("$LINKSEND" --task carry --print-start) || hil_fail "linksend --print-start failed"
rig_drives "$start"
rig_fw_up
hil_check "watchdog_test sent" cansend "$CAN" 680#0700000000000000
hil_check "the image stopped its loop" image_wait_line 'watchdog test: the loop stops here' 10
hil_check "the image rebooted, reset by its loop watchdog" \
  image_wait_line ': boot \(reset: loop watchdog: the main loop stopped [0-9]+ ms at pc 0x[0-9a-f]{8};' 10
hil_result watchdog_boot "$(image_lines | grep -a ': boot (reset: loop watchdog' | tail -n 1)"
IMAGE_FROM=$(stat -c %s "$HIL_IMAGE_LOG")   # from here on: after that boot
hil_check "the image configured the drives again (READY)" image_wait_line 'state ready' 60
rig_fw_down
hil_stop drives 5
