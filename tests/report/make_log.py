"""Writes a synthetic rig log with the PyPI lcm EventLog (not the report's reader): 5 s at 100 Hz, 2 EEs,
RUN from 0.5 s, the object moving from 2 s, EE position error 1 mm * exp(-t); EE_STATE 3 lost, one garbled.
With --vision, as kinsync-vision's: the targets' velocity never 0 (its noise), and at 5 Hz its
OBJECT_POSES (published 80 ms after capture, 1 mm off in x) and VISION_TRUTH (moving from 2 s).
Events are logged on another clock than the messages' (a recorder's wall clock, the publishers'
CLOCK_MONOTONIC): 10 ms later than their utime, plus LOG_CLOCK.

usage: make_log.py LOG GENERATED_PYTHON_DIR [--vision]"""
import math
import sys

sys.path.insert(0, sys.argv[2])
import kinsync  # noqa: E402
import lcm  # noqa: E402


VISION = "--vision" in sys.argv[3:]
LOG_CLOCK = 1_700_000_000_000_000  # us: the log's clock minus the messages'


def ee_state(k, t, utime):
    m = kinsync.ks_ee_state_t()
    m.seq, m.utime, m.n_ees = k, utime, 2
    moving = t > 2.0
    m.position = [[0.1 * i + 1e-3 * math.exp(-t), 0.2, 0.3] for i in range(2)]
    m.rotvec = [[0.0, 0.0, 0.1]] * 2
    m.target_position = [[0.1 * i + (0.01 * (t - 2) if moving else 0.0), 0.2, 0.3] for i in range(2)]
    m.target_rotvec = [[0.0, 0.0, 0.1]] * 2
    m.pos_error = [1e-3 * math.exp(-t)] * 2
    m.rot_error = [1e-4] * 2
    m.velocity = [[0.0] * 6] * 2
    m.target_velocity = [[0.01 if moving else 0.002 if VISION else 0.0, 0, 0, 0, 0, 0]] * 2
    return m


def object_poses(k, stamp, utime, dx, source):
    """Object frame 0 at x = 0.01 m/s from 2 s (+ dx), stamped at stamp."""
    f = kinsync.ks_object_frame_t()
    f.id, f.stamp_us, f.quality = 0, stamp, 1.0
    f.position = [0.01 * max(0.0, (stamp - 1e9) * 1e-6 - 2.0) + dx, 0.2, 0.3]
    f.orientation = [1.0, 0.0, 0.0, 0.0]
    m = kinsync.ks_object_poses_t()
    m.utime, m.seq, m.source, m.n_frames, m.frames = utime, k, source, 1, [f]
    return m


def planner_status(k, t, utime):
    m = kinsync.ks_planner_status_t()
    m.seq, m.utime, m.n_ees = k, utime, 2
    m.state, m.state_name, m.reason_name = (4, "run", "none") if t > 0.5 else (3, "ready", "none")
    m.err_norm, m.gain, m.winner = [1e-3] * 2, [1.0, 1.01], [False, True]
    return m


def joint_state(k, utime):
    m = kinsync.ks_joint_state_t()
    m.seq, m.utime, m.n_joints = k, utime, 13
    m.position = [0.01 * k] * 13
    m.velocity, m.command = [0.0] * 13, [0.0] * 13
    m.statusword, m.drive_state = [0x27] * 13, ["operation_enabled"] * 13
    return m


log = lcm.EventLog(sys.argv[1], "w", overwrite=True)
for k in range(500):
    t = k * 0.01
    utime = int(1e9 + t * 1e6)
    logged = LOG_CLOCK + utime + 10000
    log.write_event(logged, "PLANNER_STATUS", planner_status(k, t, utime).encode())
    log.write_event(logged, "JOINT_STATE", joint_state(k, utime).encode())
    if k != 3:  # lost
        log.write_event(logged, "EE_STATE", ee_state(k, t, utime).encode())
    if VISION and k % 20 == 0:  # 5 Hz
        log.write_event(logged, "OBJECT_POSES", object_poses(k // 20, utime, utime + 80000, 1e-3, "vision").encode())
        log.write_event(logged, "VISION_TRUTH", object_poses(k // 20, utime, utime + 80000, 0.0, "synthetic camera").encode())
log.write_event(LOG_CLOCK + int(1e9 + 6e6), "EE_STATE", b"garbage")
log.close()
