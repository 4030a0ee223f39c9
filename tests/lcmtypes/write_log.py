"""Writes an LCM log of sample kinsync messages (tools/spy/ks_samples.py) with lcm.EventLog, no
network needed, then reads it back and decodes every event with the generated Python types.

  write_log.py --types DIR --out FILE [--seed S] [--count N] [--mutate CHANNEL:K]
  write_log.py --types DIR --out FILE --bad

--count N messages per channel, interleaved (k = 0 for every channel, then k = 1, ...).
--mutate CHANNEL:K changes one value of that message after it was made (the Java test must notice).
--bad writes a log for the checker's own test: the expected findings are printed as JSON.
Exit status: 0 when the log reads back equal to what was written, 1 otherwise, 2 for bad usage.
"""
import argparse
import json
import math
import os
import sys

import lcm


def parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--types", required=True, help="build/lcmtypes/python")
    p.add_argument("--out", required=True)
    p.add_argument("--seed", type=int, default=20240611)
    p.add_argument("--count", type=int, default=6)
    p.add_argument("--mutate", default="")
    p.add_argument("--bad", action="store_true")
    return p.parse_args()


def good_events(s, a):
    events = []
    for k in range(a.count):
        for ch, (name, _) in enumerate(s.CHANNELS):
            m = s.sample(ch, k, a.seed)
            if a.mutate == f"{name}:{k}":
                mutate(m)
            events.append((m.utime, name, m.encode()))
    return events


def mutate(m):
    """The smallest change: one ulp in the first double found, else seq + 1."""
    for f in m.__slots__:
        v = getattr(m, f)
        if isinstance(v, list) and v and isinstance(v[0], list):
            v, f = v[0], f + "[0]"
        if isinstance(v, list) and v and isinstance(v[0], float):
            v[0] = math.nextafter(v[0], math.inf)
            print(f"write_log: mutated {f}[0]")
            return
    m.seq += 1
    print("write_log: mutated seq")


def bad_events(s, a):
    """Two OBJECT_POSES lost (seq gap), a JOINT_STATE carrying a ks_fault_t, a truncated EE_STATE,
    an event on a channel that is not kinsync's, and every other channel complete."""
    events, expect = [], {"OTHER_CHANNEL": 1, "channels": {}}
    for ch, (name, _) in enumerate(s.CHANNELS):
        ks = [k for k in range(a.count) if not (name == "OBJECT_POSES" and k in (2, 3))]
        failures = 0
        for k in ks:
            data = s.sample(ch, k, a.seed).encode()
            if name == "JOINT_STATE" and k == 1:
                data, failures = s.sample(4, k, a.seed).encode(), failures + 1
            if name == "EE_STATE" and k == 4:
                data, failures = data[:-5], failures + 1
            events.append((s.T0 + k, name, data))
        expect["channels"][name] = {"events": len(ks), "failures": failures,
                                    "lost": 2 if name == "OBJECT_POSES" else 0}
    events.append((s.T0, "OTHER_CHANNEL", b"not an lcm message"))
    return events, expect


def main():
    a = parse()
    sys.path.insert(0, a.types)
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools", "spy"))
    import ks_samples as s
    if a.bad:
        events, expect = bad_events(s, a)
    else:
        events, expect = good_events(s, a), None
    log = lcm.EventLog(a.out, "w", overwrite=True)
    for utime, channel, data in events:
        log.write_event(utime, channel, data)
    log.close()

    # read back: same events in the same order, and each good one decodes to what was encoded
    types = dict(s.CHANNELS)
    back = [(e.timestamp, e.channel, e.data) for e in lcm.EventLog(a.out, "r")]
    if back != events:
        print(f"write_log: {a.out} reads back {len(back)} events differing from the {len(events)} written")
        return 1
    if not a.bad:
        for _, channel, data in events:
            m = getattr(s.kinsync, types[channel]).decode(data)
            if m.encode() != data:
                print(f"write_log: {channel} seq {m.seq}: Python decode + encode differs from the original")
                return 1
    print(f"write_log: {a.out}: {len(events)} events, read back and decoded")
    if expect:
        print(json.dumps(expect, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
