#!/usr/bin/python3
"""Seed corpora for the libFuzzer harnesses of tests/fuzz from logs: a candump -L log of the joint bus
(the rig's build/demo/*/candump.log, or the in-memory rig's from rig_candump) and an LCM log
(the rig's run.lcmlog, or tests/lcmtypes/write_log.py's samples). Each seed is written in its harness's
input format (the header comment of tests/fuzz/fuzz_NAME.*) to OUT/NAME/NAME-K:

  seeds.py --candump FILE [--lcmlog FILE --types build/lcmtypes/python] --out tests/fuzz/corpus

candump gives link (host-link frames), slcan (every frame as SLCAN lines), canopen (the drives' frames
with the time between them), app (the RUN part: host and drive frames with time steps); the LCM log
gives gateway_lcm (OBJECT_POSES and COMMAND messages); planner seeds are made here (no log holds the
planner's input). Exit status 0, 1 for a log that cannot be read, 2 for bad usage.
"""
import argparse
import os
import re
import struct
import sys

LINE = re.compile(r"^\((\d+)\.(\d{6})\) \S+ ([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)$")
DRIVE_BASES = (0x080, 0x180, 0x580, 0x700)  # EMCY, TPDO1, SDO_TX, heartbeat: what drives send


def read_candump(path):
    frames = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            m = LINE.match(line.strip())
            if not m or len(m.group(4)) % 2 or len(m.group(4)) > 16:
                sys.exit(f"seeds.py: {path}:{n}: not a candump -L line of a classical CAN frame: {line.strip()!r}")
            t_us = int(m.group(1)) * 1000000 + int(m.group(2))
            frames.append((t_us, int(m.group(3), 16), bytes.fromhex(m.group(4))))
    if not frames:
        sys.exit(f"seeds.py: {path}: no frames")
    return frames


def frame_bytes(fid, data):
    """fuzz_input.h's frame: id (2 bytes LE), DLC, 8 data bytes."""
    return struct.pack("<HB", fid, len(data)) + data.ljust(8, b"\0")


def from_drive(fid):
    return any(b < fid <= b + 24 for b in DRIVE_BASES)


def chunks(items, size, most):
    step = max(size, len(items) // most)
    return [items[k:k + size] for k in range(0, len(items), step)][:most]


def time_op(op, dt_us, unit_us, most):
    """An operation that lets dt_us pass (several when one cannot carry it)."""
    out = b""
    while dt_us >= unit_us:
        k = min(dt_us // unit_us, most)
        out += op(k)
        dt_us -= k * unit_us
    return out


def link_seeds(frames):
    link = [frame_bytes(i, d) for _, i, d in frames if 0x680 <= i <= 0x6A3]
    return [b"".join(c) for c in chunks(link, 64, 12)]


def slcan_seeds(frames):
    lines = [b"t%03X%d%s\r" % (i, len(d), d.hex().upper().encode()) for _, i, d in frames]
    return [b"C\rS8\rO\r" + b"".join(c) for c in chunks(lines, 40, 8)]


def canopen_seeds(frames):
    """fuzz_canopen.c: n_drives - 1, refusal mask 0, start time; op 6 = time (16 us units), op 0 = frame."""
    drive = [(t, i, d) for t, i, d in frames if from_drive(i)]
    n_drives = max((i & 0x7F) for _, i, _ in drive)
    seeds = []
    for c in [drive[:600]] + chunks(drive[600:], 200, 6):
        if not c:
            continue
        s, t0 = struct.pack("<BBI", n_drives - 1, 0, c[0][0] & 0xFFFFFFFF), c[0][0]
        for t, i, d in c:
            s += time_op(lambda k: struct.pack("<BH", 6, k), t - t0, 16, 0xFFFF) + b"\0" + frame_bytes(i, d)
            t0 = t
        seeds.append(s)
    return seeds


def app_seeds(frames):
    """fuzz_app.c (starts in RUN): op 2 = time (100 us units, at most 100), op 0 = frame; after the first START."""
    start = next((k for k, (_, i, d) in enumerate(frames) if i == 0x680 and d[:1] == b"\x01"), 0)
    seeds = []
    for c in chunks(frames[start:], 80, 8):
        s, t0 = b"", c[0][0]
        for t, i, d in c:
            s += time_op(lambda k: struct.pack("<BB", 2, k - 1), t - t0, 100, 100) + b"\0" + frame_bytes(i, d)
            t0 = t
        seeds.append(s)
    return seeds


def planner_seeds():
    """fuzz_planner.c: robot, mode, then tagged values (tag < 64: the plausible value): plausible runs of
    either robot and method, and one with every value raw and NaN."""
    seeds = [bytes([robot, mode]) + bytes(400) for robot in (0, 1) for mode in (0, 3)]
    nan = struct.pack("<f", float("nan"))
    seeds.append(bytes([0, 3]) + bytes(60) + (b"\xf0" + nan) * 40)
    return seeds


def read_lcmlog(path):
    """(timestamp us, channel, data) of every event of an LCM log file."""
    events = []
    with open(path, "rb") as f:
        blob = f.read()
    k = 0
    while k < len(blob):
        if len(blob) - k < 28:
            sys.exit(f"seeds.py: {path}: truncated event header at byte {k}")
        magic, _, t_us, n_ch, n_data = struct.unpack(">IqqII", blob[k:k + 28])
        if magic != 0xEDA1DA01 or k + 28 + n_ch + n_data > len(blob):
            sys.exit(f"seeds.py: {path}: not an LCM log event at byte {k}")
        ch = blob[k + 28:k + 28 + n_ch].decode("ascii", "replace")
        events.append((t_us, ch, blob[k + 28 + n_ch:k + 28 + n_ch + n_data]))
        k += 28 + n_ch + n_data
    return events


def gateway_seeds(events, types):
    """fuzz_gateway_lcm.c: host time (4 + 4 bytes), firmware time, then op 0 = OBJECT_POSES and op 2 =
    COMMAND messages (2-byte length, bytes); the host time is just after the first poses' newest stamp."""
    sys.path.insert(0, types)
    import kinsync  # noqa: E402 (the generated types, from --types)
    msgs = [(ch, d) for _, ch, d in events if ch in ("OBJECT_POSES", "COMMAND")]
    stamps = [max((f.stamp_us for f in kinsync.ks_object_poses_t.decode(d).frames), default=0)
              for ch, d in msgs if ch == "OBJECT_POSES"]
    now = (stamps[0] if stamps else 0) + 1000
    head = struct.pack("<III", now & 0xFFFFFFFF, (now >> 32) & 0xFFFF, 1000000)
    ops = [struct.pack("<BH", 0 if ch == "OBJECT_POSES" else 2, len(d)) + d for ch, d in msgs]
    return [head + b"".join(c) for c in chunks(ops, 6, 8)]


def write(out, name, seeds):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    for k, s in enumerate(seeds):
        with open(os.path.join(d, f"{name}-{k}"), "wb") as f:
            f.write(s)
    print(f"seeds.py: {len(seeds)} seeds in {d}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--candump", required=True)
    p.add_argument("--lcmlog")
    p.add_argument("--types", default="build/lcmtypes/python")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    try:
        frames = read_candump(a.candump)
        events = read_lcmlog(a.lcmlog) if a.lcmlog else None
    except OSError as e:
        print(f"seeds.py: {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
    write(a.out, "link", link_seeds(frames))
    write(a.out, "slcan", slcan_seeds(frames))
    write(a.out, "canopen", canopen_seeds(frames))
    write(a.out, "app", app_seeds(frames))
    write(a.out, "planner", planner_seeds())
    if events is not None:
        write(a.out, "gateway_lcm", gateway_seeds(events, a.types))
    return 0


if __name__ == "__main__":
    sys.exit(main())
