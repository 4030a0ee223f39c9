"""Writes a synthetic fault sweep (not with the judge's readers): a candump -L log, an LCM log (the PyPI
lcm EventLog) and the scenario's record (sweep.tsv), 30 s at 50 Hz, with nine injections whose outcome
is known by construction (EXPECTED, written to DIR/expected.json for test_sweep_table.py):

  1 drive_silent node 5    held 10 SYNCs after its last frame (bound 10)            detected, recovered
  2 heartbeat_lost node 7  held 21 SYNCs after its last heartbeat (bound 20)        late, recovered
  3 emcy node 3            held at the SYNC after the EMCY                          detected, recovered
  4 drive_fault node 9     held in the period of the fault bit, no FAULTS message  not on LCM, recovered
  5 nonfinite_pose         the gateway's FAULTS event 40 ms later, RUN throughout  detected (2), recovered
  6 jumping_pose           held at the SYNC after the jumped pose                   detected, recovered
  7 stale_poses            held 21 SYNCs after the last pose, at the first SYNC    detected, never RUN again
                           past 400 ms after its stamp
  8 gateway_killed         no FAULTS; the new gateway's PLANNER_STATUS: hold, stale detected, recovered
  9 vision_killed          held a SYNC after the first past 400 ms (22 SYNCs)     late, recovered
  and a hold nobody injected at 29 s.

usage: make_sweep_logs.py DIR GENERATED_PYTHON_DIR"""
import json
import os
import struct
import sys

sys.path.insert(0, sys.argv[2])
import kinsync  # noqa: E402
import lcm  # noqa: E402

OUT = sys.argv[1]
T0 = 1_700_000_000.0  # CLOCK_REALTIME s of SYNC 0
P = 0.02
N_SYNC = 1500
REASON = {"drive_silent": 1, "heartbeat_lost": 2, "drive_fault": 3, "emcy": 4, "target_stale": 5, "target_invalid": 6}

# index, kind, node, code, injected (s after T0), recovery step (s), held at SYNC k (+2 ms), RUN again (s)
INJECTIONS = [
    (1, "drive_silent", 5, 0, 2.0, 3.0, 110, 3.1),       # last frame: its TPDO1 after SYNC 100
    (2, "heartbeat_lost", 7, 0, 5.0, 6.0, 266, 6.1),     # last heartbeat 4.907 s; SYNC 246 is the first after
    (3, "emcy", 3, 0x2310, 8.0, 9.0, 401, 9.1),          # the EMCY at 8.0105 s
    (4, "drive_fault", 9, 0, 11.0, 12.0, 551, 12.1),     # the fault bit in the TPDO1s of SYNC 551..599
    (5, "nonfinite_pose", 0, 0, 14.0, 14.0, None, None),
    (6, "jumping_pose", 0, 0, 17.0, 18.0, 851, 18.1),    # its LINK_POSE_STAMP at 17.0088 s
    (7, "stale_poses", 0, 0, 20.0, 21.0, 1019, 23.5),    # last pose 19.971 s, SYNC 999 the first after; RUN
    (8, "gateway_killed", 0, 0, 23.0, 24.0, 1169, 24.6),  # only in the next window; last pose 22.971 s
    (9, "vision_killed", 0, 0, 26.0, 27.0, 1320, 27.8),  # last pose 25.971 s: SYNC 1319 is the first past 400 ms
]
STALE = {"stale_poses": "target_stale", "gateway_killed": "target_stale", "vision_killed": "target_stale",
         "jumping_pose": "target_invalid"}
FW_T0_US = 1_000_000   # the firmware's clock at SYNC 0; a pose is stamped 3 ms before it reaches the bus
EXPECTED = {  # kind: (detected, latency max, recovered), one injection each
    "drive_silent": (1, 10, 1), "heartbeat_lost": (0, 21, 1), "emcy": (1, 1, 1), "drive_fault": (0, 0, 1),
    "nonfinite_pose": (1, 2, 1), "jumping_pose": (1, 1, 1), "stale_poses": (1, 21, 0), "gateway_killed": (1, 21, 1),
    "vision_killed": (0, 22, 1),
}
SKIPPED_BEATS = {5: range(20, 31), 7: range(50, 61)}  # heartbeats j (at 0.1 j + 0.001 node s) not sent
UNEXPECTED_S = 29.0


def sync_t(k):
    return T0 + k * P


def hex_frame(t, can_id, data):
    return f"({t:.6f}) vcan0 {can_id:03X}#{data.hex().upper()}\n"


def pose(t, seq, x):
    """LINK_POSE_X, _Y, _Z, _STAMP of frame 0 from t on, 0.1 ms apart, stamped 3 ms before the STAMP frame."""
    stamp = FW_T0_US + round((t + 0.0003 - T0 - 0.003) * 1e6)
    parts = [struct.pack("<BBiH", seq, 0, round(x * 1e6), 0)] + [struct.pack("<BBiH", seq, 0, 0, 0)] * 2
    parts.append(struct.pack("<BBIBB", seq, 0, stamp, 255, 0))
    return [(t + 0.0001 * i, 0x690 + i, d) for i, d in enumerate(parts)]


def candump():
    lines = []
    pose_gaps = [(20.0, 21.0), (23.0, 24.5), (26.0, 27.5)]   # the pose source paused; the gateway dead; killed
    holds = {inj[6]: inj for inj in INJECTIONS if inj[6] is not None}
    for k in range(N_SYNC):
        t = sync_t(k)
        lines.append((t, 0x080, b""))
        lines.append((t + 0.0025, 0x6A0, struct.pack("<BBBBI", 4, 0, 7, 0, FW_T0_US + k * 20000)))  # after a hold
        for n in range(1, 14):
            if n == 5 and 100 < k <= 152:  # silenced from 2.0015 s to 3.04 s
                continue
            sw = 0x1237 | (0x0008 if n == 9 and 551 <= k < 600 else 0)
            lines.append((t + 0.001, 0x180 + n, struct.pack("<Hi", sw, 1000 * n)))
            lines.append((t + 0.0012, 0x200 + n, struct.pack("<Hi", 0x000F, 1000 * n)))  # RPDO1: not read
        if k in holds:
            _, kind, node, code = holds[k][:4]
            lines.append((t + 0.002, 0x6A3, struct.pack("<BBHI", REASON[STALE.get(kind, kind)], node, code, 1000 + k)))
    # the unexpected hold
    lines.append((T0 + UNEXPECTED_S + 0.002, 0x6A3, struct.pack("<BBHI", 5, 0, 0, 9999)))
    for j in range(int(30 / 0.1)):
        for n in range(1, 14):
            t = T0 + 0.1 * j + 0.001 * n
            if j in SKIPPED_BEATS.get(n, ()):
                continue
            lines.append((t, 0x700 + n, b"\x05"))
    lines.append((T0 + 8.0105, 0x083, struct.pack("<HB5x", 0x2310, 0x03)))   # node 3's EMCY
    seq = 0
    for j in range(int(30 * 30)):
        t = T0 + j / 30.0 + 0.004
        if any(a <= t - T0 < b for a, b in pose_gaps):
            continue
        seq = (seq + 1) % 256
        lines += pose(t, seq, 0.1)
    lines += pose(T0 + 17.0085, 0xEE, 0.2)   # the jumped pose: the source's x + 0.1 m; its STAMP at 17.0088 s
    lines.sort(key=lambda x: x[0])
    with open(os.path.join(OUT, "candump.log"), "w") as f:
        f.writelines(hex_frame(*x) for x in lines)


def fault(source, reason, detail):
    m = kinsync.ks_fault_t()
    m.source, m.reason_name, m.reason, m.detail, m.text = source, reason, REASON.get(reason, 0), detail, reason
    return m


def status(k, state, reason):
    m = kinsync.ks_planner_status_t()
    m.seq, m.n_ees = k, 2
    m.state_name, m.reason_name = state, reason
    m.state = {"run": 4, "hold": 5}[state]
    m.err_norm, m.gain, m.winner = [0.0] * 2, [1.0] * 2, [False] * 2
    return m


def poses(x, source):
    f = kinsync.ks_object_frame_t()
    f.id, f.quality, f.position, f.orientation = 0, 1.0, [x, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    m = kinsync.ks_object_poses_t()
    m.source, m.n_frames, m.frames = source, 1, [f]
    return m


def state_at(t):
    """The firmware's state by the plan above (s after T0)."""
    for _, kind, _, _, _, _, k, t_run in INJECTIONS:
        if k is not None and sync_t(k) - T0 < t < t_run:
            return "hold", STALE.get(kind, kind)
    return ("hold", "target_stale") if t > UNEXPECTED_S else ("run", "none")


def lcm_log():
    log = lcm.EventLog(os.path.join(OUT, "run.lcmlog"), "w", overwrite=True)
    events = []
    for k in range(N_SYNC):
        t = k * P + 0.003
        if 23.0 <= t < 24.3:
            continue  # no gateway
        events.append((t, "PLANNER_STATUS", status(k, *state_at(t))))
    # the gateway relays every hold but drive_fault's (planted) and gateway_killed's (no gateway then)
    for _, kind, _, _, _, _, k, _ in INJECTIONS:
        if kind in ("drive_silent", "heartbeat_lost", "emcy", "jumping_pose", "stale_poses", "vision_killed"):
            events.append((k * P + 0.004, "FAULTS", fault("firmware", STALE.get(kind, kind), 1000 + k)))
    for j in range(int(30 * 30)):   # the pose source
        events.append((j / 30.0 + 0.003, "OBJECT_POSES", poses(0.1, "taskgen")))
    events.append((14.01, "OBJECT_POSES", poses(float("nan"), "fault_sweep")))
    events.append((14.04, "FAULTS", fault("gateway", "lcm_not_finite", 1)))   # 1.5 periods later
    events.append((17.005, "OBJECT_POSES", poses(0.2, "fault_sweep")))
    events.sort(key=lambda e: e[0])
    for t, ch, m in events:
        log.write_event(int(round((T0 + t) * 1e6)), ch, m.encode())
    log.close()


def record():
    with open(os.path.join(OUT, "sweep.tsv"), "w") as f:
        for i, kind, node, code, t_inj, t_rec, _, _ in INJECTIONS:
            f.write(f"{i}\t{kind}\t{node}\t{code}\t{T0 + t_inj:.6f}\t{T0 + t_rec:.6f}\n")


candump()
lcm_log()
record()
with open(os.path.join(OUT, "expected.json"), "w") as f:
    json.dump(EXPECTED, f)
