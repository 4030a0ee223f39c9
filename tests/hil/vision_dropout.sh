#!/usr/bin/env bash
# A camera drop-out mid-task: vision_carry with no frames for 0.5 s from 5 s into the motion. The
# firmware sees its targets go stale, holds (one FW_FAULT target_stale), and runs and tracks again
# once poses return; judged as vision_carry outside the drop-out (lcm_judge.py --dropout).
# hil-timeout: 300
. "$REPO/tools/hil/lib.sh"
. "$REPO/tests/hil/lcm_common.sh"
. "$REPO/tests/hil/vision_common.sh"
set -u
DROP_AT=5.0   # s of task time (the motion starts after the reach's REACH_S)
DROP_LEN=0.5
VISION_ARGS=(--dropout "$(awk -v r="$REACH_S" -v t="$DROP_AT" 'BEGIN { print r + t }'):$DROP_LEN")
JUDGE_ARGS=(--dropout "$DROP_AT:$(awk -v t="$DROP_AT" -v l="$DROP_LEN" 'BEGIN { print t + l }')")
rig_lcm_task carry
