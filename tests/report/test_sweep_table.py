#!/usr/bin/python3
"""The fault sweep's judge (tests/hil/sweep_judge.py, tools/report/sweep_table.py) on a synthetic sweep
(make_sweep_logs.py, which writes the candump and LCM logs itself): per kind the injections, detections,
latency and recoveries known by construction, exactly the failures planted (a late hold, a stale hold a
SYNC after the first past the pose timeout, a hold missing on LCM, no RUN after a recovery, a kind never
injected, a hold nobody injected, too few injections), a bad record refused; and the rig report's sweep
section (rig_report.py --sweep)."""
import json
import os
import subprocess
import tempfile

from report_checks import BUILD, HERE, REPO, VENV, check, done


def judge(d, record):
    return subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tests", "hil", "sweep_judge.py"), "--record", record,
                           "--candump", os.path.join(d, "candump.log"), "--lcmlog", os.path.join(d, "run.lcmlog"),
                           "--rate", "50", "--silent-periods", "10", "--pose-timeout", "400", "--build", BUILD,
                           "--json", os.path.join(d, "sweep.json")], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    py = os.path.join(VENV, "bin", "python")
    gen = os.path.join(BUILD, "lcmtypes", "python")
    subprocess.run([py, os.path.join(HERE, "make_sweep_logs.py"), d, gen], check=True)
    expected = json.load(open(os.path.join(d, "expected.json")))
    r = judge(d, os.path.join(d, "sweep.tsv"))
    check(r.returncode == 1, f"sweep_judge exit 1 (got {r.returncode}: {r.stderr.strip()[-300:]})")
    res = json.load(open(os.path.join(d, "sweep.json")))
    table = res["table"]
    check(res["bounds"] == {"silent": 10, "heartbeat": 20, "stale": 21, "period": 1, "gateway": 20},
          f"bounds at 50 Hz, 10 silent periods, 350 / 400 ms ({res['bounds']})")
    for kind, (det, lat, rec) in expected.items():
        row = table[kind]
        got = (row["injections"], row["detected"], row["latency_max_periods"], row["recovered"])
        check(got == (1, det, lat, rec), f"{kind}: 1 injection, {det} detected, latency {lat}, {rec} recovered ({got})")
    check(table["host_link_lost"]["injections"] == 0 and table["host_link_lost"]["latency_max_periods"] is None,
          "host_link_lost: none")
    want = ["9 injections, want at least 20",
            "heartbeat_lost: 0/1 detected, 1 recovered "
            "(#2: held 21 periods after the drive's last heartbeat, bound 20)",
            "drive_fault: 0/1 detected, 1 recovered (#4: the hold's reason is not on LCM)",
            "stale_poses: 1/1 detected, 0 recovered (#7: no RUN after the recovery)",
            "host_link_lost: never injected",
            "vision_killed: 0/1 detected, 1 recovered (#9: held at a SYNC 432.0 ms after the newest pose's stamp, "
            "the one before at 412.0 ms (the first past 400 ms must hold))",
            "a hold nobody injected: target_stale node 0 (period 9999)"]
    check(res["failures"] == want, f"exactly the planted failures ({res['failures']})")
    stale = [i for i in res["injections"] if i["kind"] == "stale_poses"][0]
    check(stale["stale_ages_ms"] == [392.0, 412.0], f"stale_poses: the pose's age at the SYNCs around the hold "
          f"({stale['stale_ages_ms']})")
    gw = [i for i in res["injections"] if i["kind"] == "gateway_killed"][0]
    check(gw["on_lcm"] == "PLANNER_STATUS of the new gateway", f"gateway_killed: its reason from PLANNER_STATUS ({gw})")
    check("| drive_silent | jointsim silence NODE | drive_silent | 1 | 1 | 10 (10) | 1 |" in r.stdout,
          "the markdown table's drive_silent row")
    # a record line that is not one
    bad = os.path.join(d, "bad.tsv")
    with open(bad, "w") as f:
        f.write("1\tdance\t0\t0\t1.0\t2.0\n")
    r = judge(d, bad)
    check(r.returncode == 2 and "bad.tsv:1: not 'index kind node code t_inject t_recover'" in r.stderr,
          f"a bad record: exit 2 naming the line ({r.returncode}: {r.stderr.strip()})")
    # the rig report's section, on the synthetic rig log of test_rig_report.py
    log, out = os.path.join(d, "rig.lcmlog"), os.path.join(d, "report")
    subprocess.run([py, os.path.join(HERE, "make_log.py"), log, gen], check=True)
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), log, out,
                        "--build", BUILD, "--sweep", os.path.join(d, "sweep.json")], capture_output=True, text=True)
    check(r.returncode == 0, f"rig_report --sweep exit 0 ({r.stderr.strip()})")
    page = open(os.path.join(out, "index.html")).read() if r.returncode == 0 else ""
    check("<h2>Fault sweep</h2>" in page and "<tr><td>drive_silent<td>jointsim silence NODE<td>drive_silent<td>1<td>1"
          "<td>10<td>10<td>1" in page, "the report's sweep section and its drive_silent row")
    s = json.load(open(os.path.join(out, "summary.json"))) if r.returncode == 0 else {}
    check(s.get("fault_sweep") == table, "the report's summary.json carries the table")
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), log, out,
                        "--build", BUILD, "--sweep", bad], capture_output=True, text=True)
    check(r.returncode == 1 and "not a fault sweep result" in r.stderr,
          f"rig_report --sweep of a non-result ({r.stderr.strip()})")
done("test_sweep_table")
