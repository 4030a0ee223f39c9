#!/usr/bin/env bash
# Rig (b): as reach, with drive 5 silenced mid-run: HOLD within SILENT_PERIODS, reason drive_silent
# node 5 reported, and no command to that drive moves it afterwards.
# hil-timeout: 120
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/rig_common.sh"
set -u
: >"$OUT/drives.ctl"   # a regular file jointsim follows as it grows (a FIFO may not work on 9p)
rig_start --control "$OUT/drives.ctl"
sleep 4
echo "silence 5" >>"$OUT/drives.ctl"
hil_check "firmware held" hil_wait_log fw 'state hold reason drive_silent node 5' 10
sleep 2   # commands after the HOLD: buscheck checks none moves drive 5
rig_judge --silenced 5 --hold-within $SILENT_PERIODS --final-state hold
