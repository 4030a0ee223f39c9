#!/usr/bin/env bash
# Vision in the loop: the carry task with kinsync-vision's synthetic camera as the pose source
# (synthetic camera -> vision -> LCM -> gateway -> CAN -> firmware -> drives), judged as lcm_carry
# with the limits of tests/hil/lcm_limits.json's "vision" set.
# hil-timeout: 300
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/lcm_common.sh"
. "$REPO/tests/hil/vision_common.sh"
set -u
rig_lcm_task carry
