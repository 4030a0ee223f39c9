"""Publishes the sample kinsync messages (ks_samples.py) on LCM: message k of every channel, then
k + 1, ... at --rate rounds per second. For lcm-spy's screenshot and the decode test's live part.

  publish.py --types build/lcmtypes/python [--url URL] [--rate HZ] [--count N] [--seed S] [--stride S]

--count 0 (the default) publishes until killed. --stride S publishes messages S - 1, 2S - 1, ... only
(seq goes up by S): with 3, every message has 3 EEs and 15 joints, a steady picture for lcm-spy. The URL defaults to $LCM_DEFAULT_URL, else LCM's own.
"""
import argparse
import os
import sys
import time

import lcm


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--types", required=True)
    p.add_argument("--url", default=os.environ.get("LCM_DEFAULT_URL", ""))
    p.add_argument("--rate", type=float, default=10.0)
    p.add_argument("--count", type=int, default=0)
    p.add_argument("--seed", type=int, default=20240611)
    p.add_argument("--stride", type=int, default=1)
    a = p.parse_args()
    sys.path.insert(0, a.types)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import ks_samples as s
    try:
        lc = lcm.LCM(a.url) if a.url else lcm.LCM()
    except RuntimeError as x:
        sys.exit(f"publish: cannot start LCM ({x}): LCM needs a multicast route on lo: "
                 "ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo")
    i = 0
    while a.count == 0 or i < a.count:
        k = (i + 1) * a.stride - 1
        for ch, (name, _) in enumerate(s.CHANNELS):
            lc.publish(name, s.sample(ch, k, a.seed).encode())
        i += 1
        time.sleep(1.0 / a.rate)
    return 0


if __name__ == "__main__":
    sys.exit(main())
