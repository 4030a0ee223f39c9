#!/usr/bin/env bash
# Rig self-test: a scenario that hangs past its limit; the rig must kill it
# and report "scenario timed out". Used by tests/hil/test_rig.sh only.
# hil-timeout: 3
. "$REPO/tools/hil/lib.sh"
set -u
hil_result started true
sleep 600
