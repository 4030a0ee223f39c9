"""Sample kinsync LCM messages from a seed, one per (channel, index), for the decode test's log and
lcm-spy's screenshot. tests/lcmtypes/Expected.java builds the same messages in Java from the same
rules; the two must stay in step (the rules are in this file's docstrings and that file's comments).

Rules: one splitmix64 stream per message, started at  seed ^ (channel_index << 32) ^ k  where the
channel index is the position in CHANNELS and k the message's index on its channel. Fields are
drawn in the order of the .lcm file: u() = (next >>> 11) * 2^-53, real(lo, hi) = lo + (hi - lo) * u(),
below(n) = (next >>> 1) % n, i32()/i64() = the low bits of next as a signed integer,
flag() = next & 1. seq = 1000 * (channel_index + 1) + k; utime = T0 + 33333 * k + channel_index.
"""
import math
import struct

import kinsync

CHANNELS = [  # (channel, type name): the order gives the channel index
    ("OBJECT_POSES", "ks_object_poses_t"),
    ("PLANNER_STATUS", "ks_planner_status_t"),
    ("EE_STATE", "ks_ee_state_t"),
    ("JOINT_STATE", "ks_joint_state_t"),
    ("FAULTS", "ks_fault_t"),
    ("COMMAND", "ks_command_t"),
]
T0 = 1_700_000_000_000_000
M64 = (1 << 64) - 1
STATES = ["boot", "configure", "enable", "ready", "run", "hold", "fault"]
REASONS = ["none", "drive_silent", "heartbeat_lost", "drive_fault", "emcy", "target_stale", "target_invalid", "planner_error", "config_failed", "command", "task_missing"]  # docs/firmware.md
SOURCES = ["taskgen", "vision"]
FAULT_SOURCES = ["firmware", "drive", "gateway"]
DRIVE = [(0x0627, "operation_enabled"), (0x0623, "switched_on"), (0x0621, "ready_to_switch_on"),
         (0x0660, "switch_on_disabled"), (0x0608, "fault")]


class Stream:
    def __init__(self, seed, ch, k):
        self.s = (seed ^ (ch << 32) ^ k) & M64

    def next(self):
        self.s = (self.s + 0x9E3779B97F4A7C15) & M64
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
        return z ^ (z >> 31)

    def u(self):
        return (self.next() >> 11) * 2.0**-53

    def real(self, lo, hi):
        return lo + (hi - lo) * self.u()

    def f32(self, lo, hi):
        """real() rounded to float32, as LCM sends it (Java: (float) real())."""
        return struct.unpack(">f", struct.pack(">f", self.real(lo, hi)))[0]

    def below(self, n):
        return (self.next() >> 1) % n

    def signed(self, bits):
        v = self.next() & ((1 << bits) - 1)
        return v - (1 << bits) if v >> (bits - 1) else v

    def flag(self):
        return bool(self.next() & 1)

    def vecs(self, n, width, lo, hi):
        return [[self.real(lo, hi) for _ in range(width)] for _ in range(n)]


def object_poses(r, k):
    m = kinsync.ks_object_poses_t()
    m.source = SOURCES[r.below(2)]
    m.n_frames = k % 4
    for _ in range(m.n_frames):
        f = kinsync.ks_object_frame_t()
        f.id = r.below(8)
        f.stamp_us = T0 + r.below(1_000_000)
        f.position = [r.real(-1.0, 1.0) for _ in range(3)]
        q = [r.real(-1.0, 1.0) for _ in range(4)]
        n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        f.orientation = [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
        f.quality = r.f32(0.0, 1.0)
        m.frames.append(f)
    return m


def planner_status(r, k):
    m = kinsync.ks_planner_status_t()
    m.fw_time_us = r.signed(64)
    m.state = r.below(7)
    m.state_name = STATES[m.state]
    m.reason = r.below(len(REASONS))
    m.reason_name = REASONS[m.reason]
    m.fault_node = r.below(14)
    m.method_subbase, m.network, m.task_ready = r.flag(), r.flag(), r.flag()
    m.n_ees = 1 + k % 3
    m.err_norm = [r.f32(0.0, 0.1) for _ in range(m.n_ees)]
    m.gain = [r.f32(1.0, 3.0) for _ in range(m.n_ees)]
    m.winner = [r.flag() for _ in range(m.n_ees)]
    m.loop_time_us = r.below(2000)
    m.overruns, m.fw_rx_dropped, m.fw_poses_dropped = r.below(10), r.below(100), r.below(100)
    m.gw_can_rx, m.gw_can_rejects = r.below(1_000_000_000), r.below(1000)
    m.gw_lcm_rejects, m.gw_poses_sent = r.below(1000), r.below(1_000_000)
    return m


def ee_state(r, k):
    m = kinsync.ks_ee_state_t()
    m.n_ees = n = 1 + k % 3
    m.position = r.vecs(n, 3, -1.0, 1.0)
    m.rotvec = r.vecs(n, 3, -3.0, 3.0)
    m.target_position = r.vecs(n, 3, -1.0, 1.0)
    m.target_rotvec = r.vecs(n, 3, -3.0, 3.0)
    m.pos_error = [r.real(0.0, 0.01) for _ in range(n)]
    m.rot_error = [r.real(0.0, 0.05) for _ in range(n)]
    m.velocity = r.vecs(n, 6, -0.5, 0.5)
    m.target_velocity = r.vecs(n, 6, -0.5, 0.5)
    return m


def joint_state(r, k):
    m = kinsync.ks_joint_state_t()
    m.n_joints = n = 13 + k % 3
    m.position = [r.real(-3.1, 3.1) for _ in range(n)]
    m.velocity = [r.real(-1.0, 1.0) for _ in range(n)]
    m.command = [r.real(-3.1, 3.1) for _ in range(n)]
    drives = [DRIVE[r.below(len(DRIVE))] for _ in range(n)]
    m.statusword = [d[0] for d in drives]
    m.drive_state = [d[1] for d in drives]
    return m


def fault(r, k):
    m = kinsync.ks_fault_t()
    m.source = FAULT_SOURCES[r.below(3)]
    m.reason = r.below(len(REASONS))
    m.reason_name = REASONS[m.reason]
    m.node = r.below(14)
    m.emcy_code = r.signed(32)
    m.detail = r.signed(64)
    m.text = f"{m.source} {m.reason_name} node {m.node} (sample {k})"
    return m


def command(r, k):
    m = kinsync.ks_command_t()
    m.command = 1 + r.below(6)
    m.method = r.below(2)
    m.network = r.flag()
    m.param = 1 + r.below(4)
    m.value = r.f32(-10.0, 10.0)
    return m


BUILDERS = [object_poses, planner_status, ee_state, joint_state, fault, command]


def sample(ch, k, seed):
    """Message k of channel index ch."""
    m = BUILDERS[ch](Stream(seed, ch, k), k)
    m.utime = T0 + 33333 * k + ch
    m.seq = 1000 * (ch + 1) + k
    return m
