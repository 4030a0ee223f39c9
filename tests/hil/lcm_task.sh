#!/usr/bin/env bash
# Rig on LCM for one task, named by the scenario: lcm_TASK.sh (a link to this file) runs
# host/tasks/TASK.json: task generator -> LCM -> gateway -> CAN -> firmware -> drives; the reach
# converges, every EE tracks its target within tests/hil/lcm_limits.json, no LCM message lost or
# undecodable, every command within the joint limits.
# hil-timeout: 120
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/lcm_common.sh"
set -u
rig_lcm_task "${HIL_SCENARIO#lcm_}"
