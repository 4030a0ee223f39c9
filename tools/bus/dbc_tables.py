#!/usr/bin/python3
"""Prints the frames and signals of firmware/bus/kinsync.dbc as markdown tables (for docs/bus.md).

Per-node messages NAME_1..NAME_24 are shown once, as NAME_n with their id range. Run from the repo
root: ${KS_VENV:-~/.cache/kinsync/venv}/bin/python tools/bus/dbc_tables.py [DBC]"""
import re
import sys

import cantools

db = cantools.database.load_file(sys.argv[1] if len(sys.argv) > 1 else "firmware/bus/kinsync.dbc")
families = {}  # NAME or NAME_n -> messages, in file order
for m in db.messages:
    families.setdefault(re.sub(r"_\d+$", "_n", m.name), []).append(m)


def num(x):
    return "" if x is None else f"{x:g}"


print("| Frame | Id | DLC | Sender | Receivers |\n|---|---|---|---|---|")
for name, ms in families.items():
    ids = f"0x{ms[0].frame_id:03X}" + (f"–0x{ms[-1].frame_id:03X} (n = 1..{len(ms)})" if len(ms) > 1 else "")
    rx = sorted({r for s in ms[0].signals for r in s.receivers})
    print(f"| {name} | {ids} | {ms[0].length} | {', '.join(ms[0].senders)} | {', '.join(rx) or '—'} |")
for name, ms in families.items():
    if not ms[0].signals:
        continue
    print(f"\n**{name}**\n\n| Signal | Bits | Type | Scale | Range | Unit | Values |\n|---|---|---|---|---|---|---|")
    for s in ms[0].signals:
        kind = "float32" if s.is_float else ("int" if s.is_signed else "uint") + str(s.length)
        rng = "" if s.is_float else f"{num(s.minimum)} .. {num(s.maximum)}"
        vals = ", ".join(f"{k} {v}" for k, v in (s.choices or {}).items())
        print(f"| {s.name} | {s.start}..{s.start + s.length - 1} | {kind} | {num(s.scale)} | {rng} | {s.unit or ''} | {vals} |")
