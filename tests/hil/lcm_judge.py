#!/usr/bin/python3
"""Judges an LCM rig scenario from its lcm-logger log (tools/report/rig_summary.py): the reach ends
within the reach limits, every EE tracks its target within the task's limits (lcm_limits.json), no
message lost, undecodable or out of order on any kinsync channel, no firmware hold or fault.

usage: lcm_judge.py LOG TASK [--build BUILD] [--json FILE] [--limits SET]   (exit 1: a check failed)

SET is the group of task limits in lcm_limits.json: "task" (default; the posix firmware at 100 Hz)
or "image_task" (the MCU image at its rig rate); both set the same way (docs/rig.md)."""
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
a = ap.parse_args()
limits = json.load(open(os.path.join(HERE, "lcm_limits.json")))
if a.task not in limits.get(a.limits, {}):
    sys.exit(f"lcm_judge: no {a.limits} limits for task {a.task} in {HERE}/lcm_limits.json")
task_limits = limits[a.limits][a.task]
try:
    s = summarize(a.log, a.build)[0]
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


for phase, lim in (("reach_end", limits["reach"]), ("task", task_limits)):
    for i, (ee, e) in enumerate((s[phase] or {}).items()):
        p, r = bound(lim, "pos_m", i), bound(lim, "rot_rad", i)
        need(e["max_pos_err_m"] <= p, f"{phase} {ee}: position error {e['max_pos_err_m']:.6f} m > {p}")
        need(e["max_rot_err_rad"] <= r, f"{phase} {ee}: rotation error {e['max_rot_err_rad']:.6f} rad > {r}")
    need(bool(s[phase]), f"no {phase} phase in the log")
fw_faults = [f for f in s["faults"] if " firmware:" in f]
need(not fw_faults, f"firmware held or faulted: {fw_faults[:3]}")
s["limits"] = {"reach": limits["reach"], "task": task_limits, "set": a.limits}
s["failures"] = failures
text = json.dumps(s, indent=1)
if a.json:
    with open(a.json, "w") as f:
        f.write(text + "\n")
print(text)
for w in failures:
    print(f"lcm_judge: FAIL {w}", file=sys.stderr)
sys.exit(1 if failures else 0)
