# Shared by the vision_* scenarios: kinsync-vision on its synthetic camera is the pose source of the
# LCM chain (lcm_common.sh) instead of the task generator: synthetic camera -> vision -> LCM ->
# gateway -> CAN -> firmware -> drives. Sourced after lcm_common.sh. Limits: the "vision" set of
# tests/hil/lcm_limits.json (docs/rig.md says how they were set).
VISION=$bin/host/vision/kinsync-vision
RIG_LIMITS=vision
# 25 Hz, not lcm_common.sh's 50: the camera's work comes on top of the chain's, and on a slower CI
# machine's guest the processes took 1.25 CPUs of the two at 50 Hz (firmware, drives, gateway and
# recorder 0.2, 0.25, 0.3 and 0.15, vision 0.35) and the camera fell behind; at 25 Hz the chain
# takes about half and the planner still runs five times per pose (docs/rig.md)
RIG_RATE_HZ=25
# The camera: the synthetic one at 320x240 (host/vision/cameras/synthetic_320x240.yaml), 5 frames
# per second. In the TCG guest a 640x480 frame (render, then detect) took ~85 ms of CPU alone and
# 110-290 ms in the chain (latency growing until targets went stale); a 320x240 frame takes ~40 ms
# alone (measured, docs/rig.md).
VISION_CAMERA=$REPO/host/vision/cameras/synthetic_320x240.yaml
VISION_RATE=5
# Poses are stale after 700 ms here, not 400: at 5 Hz a frame arrives 200 ms after the last plus
# its latency's jitter, 400 ms after it when one was skipped while the guest's CPU was taken
# (kinsync-vision's "skipped (late)"); a slower CI machine's guest reached 441 ms of latency and
# held the firmware 17 times at 600. The 0.5 s drop-out still holds it at any latency: the frames
# on either side of it were taken 0.8 s apart.
POSE_TIMEOUT_MS=700
VISION_ARGS=()   # more kinsync-vision options (vision_dropout.sh: its --dropout)

# The pose source of rig_lcm_task (lcm_common.sh). On the LCM publishers' CPU, below the gateway:
# a frame's 85 ms of work would otherwise hold the gateway off its CPU as long; it outlives the run
# by 60 s as the generator does.
poses_from_vision() {
  POSE_PROC=vision
  hil_start vision taskset -c "$LCM_CPU" chrt -f 30 "$VISION" --task "$1" --hold "$2" --rate "$VISION_RATE" \
    --calibration "$VISION_CAMERA" --duration "$(awk -v h="$2" -v d="$3" 'BEGIN { print h + d + 60 }')" "${VISION_ARGS[@]}"
  # its first frame starts its clock (the hold); loading its 260 shared libraries took up to 12 s in
  # the guest (once warm, see below), and the reach would lose that: the run's time starts with its
  # first status line
  hil_check "kinsync-vision publishing" hil_wait_log vision ' fps [|] ' 60
}
POSE_SOURCE=poses_from_vision

# Its shared libraries into the guest's page cache before the chain starts: read cold through the
# host's file system they took 20 s here and about 50 s of a slower CI machine's 60 s wait.
hil_check "kinsync-vision loads" hil_run vision_warmup "$VISION" --help
