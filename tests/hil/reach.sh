#!/usr/bin/env bash
# Rig (a): posix firmware + simulated drives for dual_arm_13; every drive reaches Operation
# Enabled, the planner reaches the carry task's initial grasp from targets sent over the host
# link by kinsync-linksend; final EE errors (FK of the drives' own feedback) within 1 mm / 0.01 rad.
# hil-timeout: 120
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/rig_common.sh"
set -u
rig_start
rig_wait_errors 1e-4 40
rig_judge --max-pos-err 1e-3 --max-rot-err 0.01 --final-state run
