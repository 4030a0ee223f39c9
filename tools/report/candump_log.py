"""Reads candump logs (`candump -L`: "(SEC.USEC) IF ID#DATA" per line) and decodes their frames with the
project's DBC (firmware/bus/kinsync.dbc: little-endian signals and value tables), for reports that need
the bus as well as the LCM log. Pure Python: quick to load in the rig's guest."""
import os
import re

LINE = re.compile(r"^\((\d+\.\d+)\) \S+ ([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)$")
MESSAGE = re.compile(r"^BO_ (\d+) (\w+): (\d+) ")
SIGNAL = re.compile(r"^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\)")
VALUES = re.compile(r"^VAL_ (\d+) (\w+) (.*);\s*$")
PAIR = re.compile(r'(\d+) "([^"]*)"')


class CandumpError(Exception):
    pass


def frames(path, ids):
    """(time s, id, data bytes) of every standard frame of the log whose id is in ids, in log order.
    CandumpError names the file and line of anything that is not a candump -L frame."""
    try:
        f = open(path)
    except OSError as e:
        raise CandumpError(f"{path}: cannot open ({e.strerror})")
    out = []
    with f:
        for n, line in enumerate(f, 1):
            m = LINE.match(line.rstrip("\n"))
            if not m:
                raise CandumpError(f"{path}:{n}: not a candump -L frame: {line.strip()[:60]!r}")
            can_id = int(m.group(2), 16)
            if can_id in ids:
                data = m.group(3)
                if len(data) % 2 or len(data) > 16:
                    raise CandumpError(f"{path}:{n}: {len(data)} hex digits of data")
                out.append((float(m.group(1)), can_id, bytes.fromhex(data)))
    return out


class Dbc:
    """The DBC's messages: decode(id, data) -> {signal: value}, with value names where the DBC has them."""

    def __init__(self, repo):
        self.path = os.path.join(repo, "firmware", "bus", "kinsync.dbc")
        self.signals, self.sizes, self.names = {}, {}, {}
        frame = None
        with open(self.path) as f:
            for line in f:
                m = MESSAGE.match(line)
                if m:
                    frame = int(m.group(1))
                    self.signals[frame], self.sizes[frame] = {}, int(m.group(3))
                    continue
                m = SIGNAL.match(line)
                if m and frame is not None:
                    self.signals[frame][m.group(1)] = (int(m.group(2)), int(m.group(3)), m.group(4) == "-",
                                                       float(m.group(5)), float(m.group(6)))
                    continue
                m = VALUES.match(line)
                if m:
                    self.names[(int(m.group(1)), m.group(2))] = {int(v): s for v, s in PAIR.findall(m.group(3))}

    def decode(self, can_id, data):
        if can_id not in self.signals:
            raise CandumpError(f"frame id 0x{can_id:03X} is not in {self.path}")
        if len(data) != self.sizes[can_id]:
            raise CandumpError(f"frame id 0x{can_id:03X}: {len(data)} bytes, the DBC says {self.sizes[can_id]}")
        raw = int.from_bytes(data, "little")
        out = {}
        for name, (start, length, signed, factor, offset) in self.signals[can_id].items():
            v = (raw >> start) & ((1 << length) - 1)
            if signed and v >> (length - 1):
                v -= 1 << length
            names = self.names.get((can_id, name))
            out[name] = names.get(v, v) if names else (v * factor + offset if factor != 1 or offset else v)
        return out
