#!/usr/bin/env bash
# The carry task on LCM with the MCU image as the firmware: task generator -> LCM -> gateway ->
# CAN -> cangw -> slcan0 -> the image's USART1 (SLCAN) -> the image -> back -> drives; judged as
# lcm_carry (tests/hil/lcm_limits.json), with the planner gain scaled to the image's rate
# (rate_task), and the image must have been the firmware on the bus.
# hil-timeout: 240
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/lcm_common.sh"
. "$REPO/tests/hil/image_common.sh"
set -u
rig_lcm_task carry
