#!/usr/bin/python3
"""tools/report/rig_report.py on a synthetic LCM log (make_log.py, written with the PyPI lcm library in
the project venv): tracking errors per phase against the closed form, lost and undecodable messages
counted, the HTML page and its plots written; with kinsync-vision's messages (make_log.py --vision),
time 0 from the synthetic camera's truth although the noisy targets move from the start, and the
vision latency and error against the closed form."""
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
    vlog, vout = os.path.join(d, "vision.lcmlog"), os.path.join(d, "vision")
    subprocess.run([os.path.join(VENV, "bin", "python"), os.path.join(HERE, "make_log.py"), vlog,
                    os.path.join(BUILD, "lcmtypes", "python"), "--vision"], check=True)
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), vlog, vout,
                        "--build", BUILD], capture_output=True, text=True)
    check(r.returncode == 0, f"vision log: rig_report exit 0 ({r.stderr.strip()})")
    v = json.load(open(os.path.join(vout, "summary.json")))
    # the truth's frame at 2.0 s is the last at rest: time 0 there (k = 200), reach end [1.5 s, 2 s)
    task = v["task"]["EE1"]["max_pos_err_m"]
    check(v["time_zero"] == "motion" and abs(task - 1e-3 * math.exp(-2.0)) < 1e-9,
          f"vision log: time 0 at the truth's motion start ({v['time_zero']}, task max error {task} = 1 mm * exp(-2))")
    reach = v["reach_end"]["EE1"]["max_pos_err_m"]
    check(abs(reach - 1e-3 * math.exp(-1.5)) < 1e-9, f"vision log: reach-end max error {reach} = 1 mm * exp(-1.5)")
    vis = v.get("vision", {})
    check(vis.get("poses") == 25 and abs(vis.get("latency_ms_median", 0) - 80) < 1e-6 and
          abs(vis.get("pos_err_mm_median", 0) - 1.0) < 1e-6, f"vision: 25 poses, 80 ms, 1 mm ({vis})")
    check(os.path.getsize(os.path.join(vout, "vision.png")) > 1000, "vision.png written")
    bad = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"),
                          os.path.join(HERE, "test.mk"), out, "--build", BUILD], capture_output=True, text=True)
    check(bad.returncode != 0 and "no LCM event" in bad.stderr, f"a non-log file is refused: {bad.stderr.strip()}")
print(f"test_rig_report: {len(fails)} failed")
sys.exit(1 if fails else 0)
