"""Reads LCM log files (lcm-logger's format) and decodes the kinsync channels with the generated
Python types (build/lcmtypes/python; no LCM library needed).

Event layout, big-endian: sync word 0xEDA1DA01, int64 event number, int64 timestamp (us),
int32 channel length, int32 data length, channel, data.
"""
import os
import struct
import sys

SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")
CHANNELS = {  # channel -> generated type name
    "OBJECT_POSES": "ks_object_poses_t",
    "COMMAND": "ks_command_t",
    "PLANNER_STATUS": "ks_planner_status_t",
    "EE_STATE": "ks_ee_state_t",
    "JOINT_STATE": "ks_joint_state_t",
    "FAULTS": "ks_fault_t",
    "VISION_TRUTH": "ks_object_poses_t",  # kinsync-vision's synthetic camera: the poses it showed
}


class LogError(Exception):
    pass


def events(path):
    """(event number, timestamp us, channel, data) of every event; LogError names the file and offset."""
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LogError(f"{path}: cannot open ({e.strerror})")
    with f:
        offset = 0
        while True:
            head = f.read(HEADER.size)
            if not head:
                return
            if len(head) < HEADER.size:
                raise LogError(f"{path}: truncated event header at byte {offset}")
            sync, number, utime, clen, dlen = HEADER.unpack(head)
            if sync != SYNC:
                raise LogError(f"{path}: byte {offset}: no LCM event (sync word 0x{sync:08X}); is it an LCM log?")
            body = f.read(clen + dlen)
            if len(body) < clen + dlen:
                raise LogError(f"{path}: truncated event {number} at byte {offset}")
            yield number, utime, body[:clen].decode("utf-8", "replace"), body[clen:]
            offset += HEADER.size + clen + dlen


def types(build="build"):
    """channel -> generated class, imported from BUILD/lcmtypes/python."""
    sys.path.insert(0, os.path.join(build, "lcmtypes", "python"))
    try:
        import kinsync
    except ImportError as e:
        raise LogError(f"no generated Python types under {build}/lcmtypes/python ({e}): run make lcmtypes")
    return {ch: getattr(kinsync, name) for ch, name in CHANNELS.items()}


def decode(path, build="build"):
    """Messages per kinsync channel, each as (log timestamp us, message), and per-channel counts:
    messages, undecodable, lost (gaps in seq), out_of_order; plus events on other channels."""
    cls = types(build)
    msgs = {ch: [] for ch in CHANNELS}
    stats = {ch: {"messages": 0, "undecodable": 0, "lost": 0, "out_of_order": 0} for ch in CHANNELS}
    other = {}
    last_seq = {}
    for _, utime, channel, data in events(path):
        if channel not in cls:
            other[channel] = other.get(channel, 0) + 1
            continue
        st = stats[channel]
        try:
            m = cls[channel].decode(data)
        except (ValueError, struct.error, UnicodeDecodeError):
            st["undecodable"] += 1
            continue
        st["messages"] += 1
        prev = last_seq.get(channel)
        if prev is not None:
            if m.seq > prev + 1:
                st["lost"] += m.seq - prev - 1
            elif m.seq <= prev:
                st["out_of_order"] += 1
        last_seq[channel] = m.seq
        msgs[channel].append((utime, m))
    return msgs, stats, other
