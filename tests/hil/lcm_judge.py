#!/usr/bin/python3
"""Judges an LCM rig scenario from its lcm-logger log (tools/report/rig_summary.py): the reach ends
within the reach limits, every EE tracks its target within the task's limits (lcm_limits.json), no
message lost, undecodable or out of order on any kinsync channel, no firmware hold or fault.

usage: lcm_judge.py LOG TASK [--build BUILD] [--json FILE] [--limits SET] [--dropout T0:T1]
(exit 1: a check failed)

SET is the group of task limits in lcm_limits.json: "task" (default; the posix firmware at 100 Hz),
"image_task" (the MCU image at its rig rate), or a set with its own "reach" limits too; docs/rig.md
says how each was set. --dropout T0:T1 (task time, s): the poses
stopped then, so the firmware must hold on stale targets in [T0, T1 + 0.3 s], and nothing else,
and run again from 1 s after T1; the hold's periods are not tracking (they are not RUN)."""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "report"))
from lcm_log import LogError  # noqa: E402
from rig_summary import summarize  # noqa: E402

LIVE = ("OBJECT_POSES", "PLANNER_STATUS", "EE_STATE", "JOINT_STATE")  # must carry messages

ap = argparse.ArgumentParser()
ap.add_argument("log")
ap.add_argument("task")
ap.add_argument("--build", default="build")
ap.add_argument("--json")
ap.add_argument("--limits", default="task")
ap.add_argument("--dropout")
a = ap.parse_args()
limits = json.load(open(os.path.join(HERE, "lcm_limits.json")))
if a.task not in limits.get(a.limits, {}):
    sys.exit(f"lcm_judge: no {a.limits} limits for task {a.task} in {HERE}/lcm_limits.json")
task_limits = limits[a.limits][a.task]
reach_limits = limits[a.limits].get("reach", limits["reach"])
try:
    s, log, _, t_zero, _ = summarize(a.log, a.build)
except LogError as e:
    sys.exit(f"lcm_judge: {e}")
failures = []


def need(ok, what):
    if not ok:
        failures.append(what)


for ch, st in s["channels"].items():
    need(st["lost"] == 0 and st["undecodable"] == 0 and st["out_of_order"] == 0,
         f"{ch}: {st['lost']} lost, {st['undecodable']} undecodable, {st['out_of_order']} out of order")
    if ch in LIVE:
        need(st["messages"] > 0, f"{ch}: no messages")
need(s["time_zero"] == "motion", "the object never moved (no task phase in the log)")
def bound(lim, key, i):
    """A limit for every EE, or a list with one per EE."""
    v = lim[key]
    return v[i] if isinstance(v, list) else v


for phase, lim in (("reach_end", reach_limits), ("task", task_limits)):
    for i, (ee, e) in enumerate((s[phase] or {}).items()):
        p, r = bound(lim, "pos_m", i), bound(lim, "rot_rad", i)
        need(e["max_pos_err_m"] <= p, f"{phase} {ee}: position error {e['max_pos_err_m']:.6f} m > {p}")
        need(e["max_rot_err_rad"] <= r, f"{phase} {ee}: rotation error {e['max_rot_err_rad']:.6f} rad > {r}")
    need(bool(s[phase]), f"no {phase} phase in the log")
fw_faults = [f for f in s["faults"] if " firmware:" in f]
if a.dropout:
    t0, t1 = (float(x) for x in a.dropout.split(":"))
    stale = [f for f in fw_faults if "target_stale" in f and t0 <= float(f.split(" s ")[0]) <= t1 + 0.3]
    need(len(stale) == 1, f"one hold on stale targets in the drop-out [{t0}, {t1 + 0.3}] s, got {stale}")
    fw_faults = [f for f in fw_faults if f not in stale]
    after = (log["utime"] - t_zero) * 1e-6 >= t1 + 1.0
    need(after.any() and bool((log["run"][after] > 0).all()), f"the firmware runs again from {t1 + 1.0} s on")
need(not fw_faults, f"firmware held or faulted: {fw_faults[:3]}")
s["limits"] = {"reach": reach_limits, "task": task_limits, "set": a.limits}
s["failures"] = failures
text = json.dumps(s, indent=1)
if a.json:
    with open(a.json, "w") as f:
        f.write(text + "\n")
print(text)
for w in failures:
    print(f"lcm_judge: FAIL {w}", file=sys.stderr)
sys.exit(1 if failures else 0)
