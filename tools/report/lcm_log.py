"""Reads LCM log files (lcm-logger's format) and decodes the kinsync channels with the generated Python
types (build/lcmtypes/python; no LCM library needed), each message bounds-checked first (lcm_bounds.py,
docs/lcm.md).

Event layout, big-endian: sync word 0xEDA1DA01, int64 event number, int64 timestamp (us),
int32 channel length, int32 data length, channel, data.
"""
import mmap
import os
import struct
import sys

from lcm_bounds import check

SYNC = 0xEDA1DA01
SYNC_BYTES = SYNC.to_bytes(4, "big")
HEADER = struct.Struct(">IqqII")
MAX_CHANNEL = 63  # LCM's longest channel name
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


def damaged(buf, pos):
    """What makes the bytes at pos no whole event (None: they are one)."""
    left = len(buf) - pos
    if left < HEADER.size:
        return f"a cut event header ({left} of {HEADER.size} bytes)"
    sync, number, _, clen, dlen = HEADER.unpack_from(buf, pos)
    if sync != SYNC:
        return f"no LCM event (sync word 0x{sync:08X})"
    if not 0 < clen <= MAX_CHANNEL:
        return f"event {number}: channel length {clen} (LCM channels have 1..{MAX_CHANNEL} bytes)"
    if clen + dlen > left - HEADER.size:
        channel = bytes(buf[pos + HEADER.size:pos + HEADER.size + clen]).decode("utf-8", "replace")
        return (f"event {number} (channel {channel}): {clen} + {dlen} bytes of channel and data, "
                f"{left - HEADER.size} left in the file")
    return None


def events(path, damage):
    """(event number, timestamp us, channel, data) of every event. A damaged stretch (no sync word, a
    length past the end of the file: a cut or corrupt log) is skipped to the next sync word and told in
    damage (a list) with the file, the byte and the event before it. LogError when the file cannot be
    read, or its first bytes are no event: it is no LCM log."""
    try:
        with open(path, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            buf = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) if size else b""
    except OSError as e:
        raise LogError(f"{path}: cannot read ({e.strerror})")
    pos, last = 0, None
    while pos < len(buf):
        bad = damaged(buf, pos)
        if bad and pos == 0:
            raise LogError(f"{path}: byte 0: {bad}; is it an LCM log?")
        if bad:
            nxt = buf.find(SYNC_BYTES, pos + 1)
            end = len(buf) if nxt < 0 else nxt
            damage.append(f"{path}: byte {pos}, after event {last}: {bad}: {end - pos} bytes skipped")
            pos = end
            continue
        _, number, utime, clen, dlen = HEADER.unpack_from(buf, pos)
        body = pos + HEADER.size
        yield number, utime, bytes(buf[body:body + clen]).decode("utf-8", "replace"), bytes(buf[body + clen:body + clen + dlen])
        pos, last = body + clen + dlen, number


def types(build="build"):
    """(channel -> generated class, the layout of every type), imported from BUILD/lcmtypes/python."""
    sys.path.insert(0, os.path.join(build, "lcmtypes", "python"))
    try:
        import kinsync
        from ks_lcm_schema import SCHEMA
    except ImportError as e:
        raise LogError(f"no generated Python types under {build}/lcmtypes/python ({e}): run make lcmtypes")
    cls = {ch: getattr(kinsync, name) for ch, name in CHANNELS.items()}
    for ch, c in cls.items():
        if c._get_packed_fingerprint() != SCHEMA[CHANNELS[ch]]["fingerprint"].to_bytes(8, "big"):
            raise LogError(f"{build}/lcmtypes/python: {CHANNELS[ch]} and ks_lcm_schema.py disagree: run make lcmtypes")
    return cls, SCHEMA


def decode(path, build="build", damage=None):
    """Messages per kinsync channel, each as (log timestamp us, message), and per-channel counts:
    messages, undecodable (refused by the bounds check, the first one's event and reason in
    first_undecodable), lost (gaps in seq), out_of_order; plus events on other channels. Damaged
    stretches of the log go to damage (a list), else to stderr."""
    cls, schema = types(build)
    msgs = {ch: [] for ch in CHANNELS}
    stats = {ch: {"messages": 0, "undecodable": 0, "first_undecodable": None, "lost": 0, "out_of_order": 0}
             for ch in CHANNELS}
    other = {}
    last_seq = {}
    told = [] if damage is None else damage
    for number, utime, channel, data in events(path, told):
        if channel not in cls:
            other[channel] = other.get(channel, 0) + 1
            continue
        st = stats[channel]
        why = check(schema, CHANNELS[channel], data)
        if why:
            st["undecodable"] += 1
            st["first_undecodable"] = st["first_undecodable"] or f"{path}: event {number} on {channel}: {why}"
            continue
        m = cls[channel].decode(data)
        st["messages"] += 1
        prev = last_seq.get(channel)
        if prev is not None:
            if m.seq > prev + 1:
                st["lost"] += m.seq - prev - 1
            elif m.seq <= prev:
                st["out_of_order"] += 1
        last_seq[channel] = m.seq
        msgs[channel].append((utime, m))
    if damage is None:
        for d in told:
            print(f"lcm_log: {d}", file=sys.stderr)
    return msgs, stats, other
