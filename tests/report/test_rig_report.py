#!/usr/bin/python3
"""tools/report/rig_report.py on a synthetic LCM log (make_log.py, written with the PyPI lcm library in
the project venv): tracking errors per phase against the closed form, lost and undecodable messages
counted, the HTML page and its plots written."""
import json
import math
import os
import subprocess
import sys
import tempfile

BUILD = os.environ.get("BUILD", "build")
VENV = os.environ.get("KS_VENV") or os.path.join(os.path.expanduser("~"), ".cache", "kinsync", "venv")
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
fails = []


def check(ok, what):
    print(("ok  " if ok else "FAIL") + " " + what)
    if not ok:
        fails.append(what)


with tempfile.TemporaryDirectory() as d:
    log, out = os.path.join(d, "run.lcmlog"), os.path.join(d, "report")
    subprocess.run([os.path.join(VENV, "bin", "python"), os.path.join(HERE, "make_log.py"), log,
                    os.path.join(BUILD, "lcmtypes", "python")], check=True)
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), log, out,
                        "--build", BUILD], capture_output=True, text=True)
    check(r.returncode == 0, f"rig_report exit 0 ({r.stderr.strip()})")
    s = json.load(open(os.path.join(out, "summary.json")))
    ee = s["channels"]["EE_STATE"]
    check(ee == {"messages": 499, "undecodable": 1, "lost": 1, "out_of_order": 0}, f"EE_STATE counts {ee}")
    check(s["channels"]["PLANNER_STATUS"]["messages"] == 500 and s["channels"]["PLANNER_STATUS"]["lost"] == 0,
          "PLANNER_STATUS: 500 messages, none lost")
    check(s["time_zero"] == "motion", "time 0 at the start of the motion")
    # the motion starts at the first period after t = 2 s (k = 201); reach end = [1.5 s, 2 s)
    task = s["task"]["EE1"]["max_pos_err_m"]
    check(abs(task - 1e-3 * math.exp(-2.01)) < 1e-9, f"task max position error {task} = 1 mm * exp(-2.01)")
    reach = s["reach_end"]["EE2"]["max_pos_err_m"]
    check(abs(reach - 1e-3 * math.exp(-1.51)) < 1e-9, f"reach-end max position error {reach} = 1 mm * exp(-1.51)")
    check(s["run_periods"] == 499 - 50, f"RUN periods {s['run_periods']} (EE_STATE rows after 0.5 s)")
    for f in ("index.html", "panels.png", "gains_states.png"):
        check(os.path.getsize(os.path.join(out, f)) > 1000, f"{f} written")
    bad = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"),
                          os.path.join(HERE, "test.mk"), out, "--build", BUILD], capture_output=True, text=True)
    check(bad.returncode != 0 and "no LCM event" in bad.stderr, f"a non-log file is refused: {bad.stderr.strip()}")
print(f"test_rig_report: {len(fails)} failed")
sys.exit(1 if fails else 0)
