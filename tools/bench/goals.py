#!/usr/bin/python3
"""make bench, last: the performance goals of the planner period (issues 12 and 13) from what this run's tools
printed into DIR: host.txt (kinsync-bench: ours and KDL), pinocchio.txt (kinsync-bench-pinocchio),
image.txt (image_bench.py: instructions on the STM32F405 image) and dls.txt (kinsync-dls-study: the float
DLS step against a long-double reference). Every number comes from this one run; a line a tool did not
print is an error naming the file and what was looked for.

usage: goals.py DIR"""
import os
import re
import sys

NUM = r"([0-9.]+(?:e[-+]?[0-9]+)?|inf|nan)"
SINGULAR_COLUMNS = slice(2, 5)  # dls.txt columns "q = 0", "q = 0 +- 1e-6..1e-2", "half q at 0"


class Missing(Exception):
    pass


def lines_of(folder, name):
    path = os.path.join(folder, name)
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return path, f.read().splitlines()
    except OSError as e:
        raise Missing(f"{path}: {e.strerror}")


def find(path, lines, pattern, what):
    rx = re.compile(pattern)
    for line in lines:
        m = rx.match(line)
        if m:
            return m
    raise Missing(f"{path}: no line with {what}")


def measures(folder):
    """[(measure, now text, value, goal)] with the goal as (comparison, bound)"""
    host, hl = lines_of(folder, "host.txt")
    pin, pl = lines_of(folder, "pinocchio.txt")
    image, il = lines_of(folder, "image.txt")
    dls, dl = lines_of(folder, "dls.txt")
    rows = []
    for robot in ("dual_arm_13", "three_arm_15"):
        m = find(pin, pl, rf"^{robot}\s+{NUM}\s+{NUM}\s+{NUM}\s+{NUM}\s+{NUM}\s+\S+$", f"{robot}'s Pinocchio timings")
        ours, pin_f, ratio = float(m.group(1)), float(m.group(3)), float(m.group(5))
        rows.append((f"{robot} traditional period, x86 -O2, ours / Pinocchio float",
                     f"{ratio:.2f} ({ours:.0f} ns / {pin_f:.0f} ns)", ratio, 0.5))
        if robot == "dual_arm_13":
            k = find(host, hl, rf"^{robot}\s+traditional\s+{NUM}\s+{NUM}\s+{NUM}$", f"{robot}'s KDL baseline")
            rows.append((f"{robot} traditional period, x86 -O2, ours / KDL",
                         f"{float(k.group(3)):.2f} ({float(k.group(1)):.0f} ns / {float(k.group(2)):.0f} ns)",
                         float(k.group(3)), 0.25))
    for method, bound in (("traditional", 15000), ("subbase", 10000)):
        m = find(image, il, rf"^{method}\s+off\s+(\d+)\s+", f"the image's {method} period (network off)")
        n = int(m.group(1))
        rows.append((f"dual_arm_13 {method} period on the STM32F405 image, instructions", f"{n:,}", n, bound))
    # the sync method's period against the traditional one's (issue 13: at most 1.2x)
    k = find(host, hl, rf"^dual_arm_13\s+traditional\s+{NUM}\s+", "dual_arm_13's traditional period")
    s = find(host, hl, rf"^dual_arm_13\s+sync\s+{NUM}\s*$", "dual_arm_13's sync period")
    ratio = float(s.group(1)) / float(k.group(1))
    rows.append(("dual_arm_13 sync period / traditional, x86 -O2",
                 f"{ratio:.2f} ({float(s.group(1)):.0f} ns / {float(k.group(1)):.0f} ns)", ratio, 1.2))
    m = find(image, il, rf"^sync / traditional \(network off\): {NUM} in instructions", "the sync / traditional ratio")
    rows.append(("dual_arm_13 sync period / traditional on the STM32F405 image, instructions", m.group(1),
                 float(m.group(1)), 1.2))
    worst = None
    for i, line in enumerate(dl):
        if line.strip().startswith("ks_dls_solve"):
            vals = [float(v) for v in line.split()[1:]]
            if len(vals) != 5:
                raise Missing(f"{dls}:{i + 1}: ks_dls_solve row has {len(vals)} values, not 5")
            w = max(vals[SINGULAR_COLUMNS])
            worst = w if worst is None else max(worst, w)
    if worst is None:
        raise Missing(f"{dls}: no ks_dls_solve row")
    rows.append(("float DLS step vs long double at singular poses (relative error, worst)", f"{worst:.1e}", worst,
                 1e-3))
    return rows


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    try:
        rows = measures(sys.argv[1])
    except Missing as e:
        sys.exit(f"goals.py: {e}")
    print("kinsync performance goals (issue 12), from this run:")
    print(f"| {'measure':<76} | {'now':<28} | {'goal':<10} | met |")
    print(f"|{'-' * 78}|{'-' * 30}|{'-' * 12}|-----|")
    for what, now, value, bound in rows:
        goal = f"<= {bound:g}" if bound < 1000 else f"<= {bound:,}"
        print(f"| {what:<76} | {now:<28} | {goal:<10} | {'yes' if value <= bound else 'no':<3} |")


if __name__ == "__main__":
    main()
