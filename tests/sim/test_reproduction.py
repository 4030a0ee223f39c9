#!/usr/bin/python3
"""Reproduction regression: the simulator's numbers stay what docs/reproduction.md reports.

Runs kinsync-sim (all scenarios, all combinations) into a scratch folder and compares with the
tables between the <!-- reproduction:... --> markers of docs/reproduction.md: three-arm periods
within +-1 period, dual-arm errors within 5 % (+ 1e-4 absolute, for the float floor).
"""
import json
import os
import re
import subprocess
import sys
import tempfile

DOC = "docs/reproduction.md"
SIM = os.path.join(os.environ.get("BUILD", "build"), "rel/tools/sim/kinsync-sim")


def table(doc, name):
    m = re.search(rf"<!-- reproduction:{name} -->(.*?)<!-- /reproduction:{name} -->", doc, re.S)
    if not m:
        sys.exit(f"{DOC}: no table marked reproduction:{name}")
    rows = []
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 1 and not set(cells[0]) <= set("-: ") and cells[0] not in ("combination", "task"):
            rows.append(cells)
    return rows


def close(got, want, rel=0.05, abs_=1e-4):
    return abs(got - want) <= rel * abs(want) + abs_


def main():
    doc = open(DOC).read()
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([SIM, "--out", out], check=True, stdout=subprocess.DEVNULL)
        runs = json.load(open(os.path.join(out, "results.json")))
    got = {(r["scenario"], r["combination"]): r["metrics"] for r in runs}
    failures, checked = [], 0

    for combo, *periods in table(doc, "three_arm"):
        m = got[("three_arm_reach", combo)]["periods_to_1e-3"]
        for i, want in enumerate(periods):
            checked += 1
            if m[i] is None or abs(m[i] - int(want)) > 1:
                failures.append(f"three_arm {combo} EE{i + 1}: periods_to_1e-3 {m[i]}, docs say {want}")

    for task, combo, p1, p2, r1, r2, gap, reach in table(doc, "dual_arm"):
        m = got[(task, combo)]
        pairs = [("max_pos_err_mm EE1", m["max_pos_err_m"][0] * 1e3, p1),
                 ("max_pos_err_mm EE2", m["max_pos_err_m"][1] * 1e3, p2),
                 ("max_rot_err_rad EE1", m["max_rot_err_rad"][0], r1),
                 ("max_rot_err_rad EE2", m["max_rot_err_rad"][1], r2),
                 ("max_velocity_error_gap", m["max_velocity_error_gap"], gap)]
        for what, value, want in pairs:
            checked += 1
            if not close(value, float(want)):
                failures.append(f"{task} {combo} {what}: {value:.6g}, docs say {want}")
        checked += 1
        if not m["reach_converged"] or abs(m["reach_periods"] - int(reach)) > 1:
            failures.append(f"{task} {combo} reach periods {m['reach_periods']}, docs say {reach}")

    for f in failures:
        print("FAIL", f)
    if checked < 12 * 6 + 12:
        print(f"FAIL only {checked} numbers found in {DOC}'s tables")
        return 1
    print(f"{checked - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
