#!/usr/bin/env bash
# Rig self-test: a scenario that always fails, with a process left running.
# tests/hil/test_rig.sh checks that it makes tools/hil/run exit 1; it is not
# in HIL_SCENARIOS.
# hil-timeout: 30
. "$REPO/tools/hil/lib.sh"
set -u
hil_start sleeper sleep 600
hil_check "one frame sent" cansend "$CAN" 001#01
hil_result frames_sent 1
hil_fail "deliberate failure (rig self-test)"
