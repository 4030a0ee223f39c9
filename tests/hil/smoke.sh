#!/usr/bin/env bash
# Rig smoke: frames sent on $CAN reach candump, the LCM route is in place.
# hil-timeout: 60
. "$REPO/tools/hil/lib.sh"
set -u

n=20
hil_result kernel "$(uname -r)"
hil_check "$CAN is up" ip link show "$CAN" up
hil_check "LCM multicast route on lo" sh -c 'ip route show dev lo | grep -q "^224.0.0.0/4"'
hil_result lcm_route true

# 20 frames with id 123 and a counting payload, then one fixed frame.
hil_check "cangen sends $n frames" hil_run cangen cangen "$CAN" -n "$n" -g 2 -I 123 -L 8 -D i -v
hil_check "cansend sends one frame" hil_run cansend cansend "$CAN" 7AB#DEADBEEF01
hil_result frames_sent $((n + 1))

hil_wait_frames $((n + 1)) '#' 10
seen=$(hil_frames)
hil_result frames_seen "$seen"
hil_result cangen_frames_seen "$(hil_frames " $CAN 123#")"
hil_result cansend_frame_seen "$([ "$(hil_frames " $CAN 7AB#DEADBEEF01$")" -eq 1 ] && echo true || echo false)"

hil_check "candump saw $n cangen frames" [ "$(hil_frames " $CAN 123#")" -eq "$n" ]
hil_check "candump saw the cansend frame" [ "$(hil_frames " $CAN 7AB#DEADBEEF01$")" -eq 1 ]
hil_check "candump saw nothing else" [ "$seen" -eq $((n + 1)) ]
