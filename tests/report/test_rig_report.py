#!/usr/bin/python3
"""tools/report/rig_report.py on a synthetic LCM log (make_log.py, written with the PyPI lcm library in
the project venv): tracking errors per phase against the closed form, lost and undecodable messages
counted, the HTML page and its plots written; with kinsync-vision's messages (make_log.py --vision),
time 0 from the synthetic camera's truth although the noisy targets move from the start, and the
vision latency and error against the closed form. Then that log with hostile messages and damage
added (hostile()): every one counted and skipped or refused with file, channel and event named, the
same numbers as before, no traceback."""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

from report_checks import BUILD, HERE, REPO, VENV, check, done


def event(number, channel, data, utime=1_700_001_004_990_000):
    """One LCM log event, by the format (docs/lcm.md), not by any reader of it."""
    return struct.pack(">IqqII", 0xEDA1DA01, number, utime, len(channel), len(data)) + channel.encode() + data


def hostile(src, dst):
    """src with, appended: issue 11's 24 bytes and a negative n_frames on OBJECT_POSES (the generated
    Python decoder takes that as no frames while n_frames says -1), an EE_STATE with trailing bytes and
    one of another EE count, a FAULTS text with HTML in it, 40 bytes of junk, and a cut last event."""
    sys.path.insert(0, os.path.join(BUILD, "lcmtypes", "python"))
    import kinsync
    p = kinsync.ks_object_poses_t()
    p.source = "vision"
    negative = p.encode()[:-2] + b"\xff\xff"
    e = kinsync.ks_ee_state_t()
    e.n_ees, e.position, e.rotvec, e.target_position, e.target_rotvec = 1, [[0.0] * 3], [[0.0] * 3], [[0.0] * 3], [[0.0] * 3]
    e.pos_error, e.rot_error, e.velocity, e.target_velocity = [5.0], [5.0], [[0.0] * 6], [[0.0] * 6]
    f = kinsync.ks_fault_t()
    f.source, f.text = "gateway", "<script>alert(1)</script>"
    with open(src, "rb") as i, open(dst, "wb") as o:
        o.write(i.read())
        o.write(event(900001, "OBJECT_POSES", bytes.fromhex("5bc2be39fb6c50b3" "0000000000000000" "00000000" "80000000")))
        o.write(event(900002, "OBJECT_POSES", negative))
        o.write(event(900003, "EE_STATE", e.encode() + b"\0"))
        o.write(event(900004, "EE_STATE", e.encode()))
        o.write(event(900005, "FAULTS", f.encode()))
        o.write(b"junk" * 10)
        o.write(event(900006, "JOINT_STATE", b"\0" * 50)[:40])


def hostile_part(d, vlog, v):
    """The hostile log's report against v, the clean one's summary."""
    hlog, hout = os.path.join(d, "hostile.lcmlog"), os.path.join(d, "hostile")
    hostile(vlog, hlog)
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), hlog, hout,
                        "--build", BUILD], capture_output=True, text=True)
    check(r.returncode == 0 and "Traceback" not in r.stderr, f"hostile log: rig_report exit 0, no traceback ({r.stderr.strip()})")
    if r.returncode != 0:
        return
    h = json.load(open(os.path.join(hout, "summary.json")))
    op, ee = h["channels"]["OBJECT_POSES"], h["channels"]["EE_STATE"]
    check(op["undecodable"] == v["channels"]["OBJECT_POSES"]["undecodable"] + 2 and op["first_undecodable"] ==
          f"{hlog}: event 900001 on OBJECT_POSES: source (byte 20): string length -2147483648, 0 bytes left "
          "(a length counts the NUL: 1 or more)", f"hostile log: OBJECT_POSES refused with file, event, reason ({op})")
    check(ee["undecodable"] == v["channels"]["EE_STATE"]["undecodable"] + 1 and ee["skipped"] == 1,
          f"hostile log: EE_STATE with a trailing byte refused, of another EE count skipped ({ee})")
    dmg = h["log_damage"]
    check(len(dmg) == 2 and dmg[0].startswith(f"{hlog}: byte ") and "after event 900005: no LCM event (sync word "
          "0x6A756E6B): 40 bytes skipped" in dmg[0] and "after event None" not in dmg[1] and
          "event 900006 (channel JOINT_STATE): 11 + 50 bytes of channel and data, 12 left in the file" in dmg[1],
          f"hostile log: junk and the cut event told, skipped ({dmg})")
    check(all(x in r.stderr for x in dmg), "hostile log: the damage on stderr too")
    same = all(h[k] == v[k] for k in ("task", "reach_end", "vision", "time_zero", "run_periods"))
    check(same, "hostile log: the same tracking, vision and time 0 as the clean log")
    page = open(os.path.join(hout, "index.html")).read()
    check("&lt;script&gt;alert(1)&lt;/script&gt;" in page and "<script>" not in page, "hostile log: FAULTS text escaped in the page")


with tempfile.TemporaryDirectory() as d:
    log, out = os.path.join(d, "run.lcmlog"), os.path.join(d, "report")
    subprocess.run([os.path.join(VENV, "bin", "python"), os.path.join(HERE, "make_log.py"), log,
                    os.path.join(BUILD, "lcmtypes", "python")], check=True)
    r = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"), log, out,
                        "--build", BUILD], capture_output=True, text=True)
    check(r.returncode == 0, f"rig_report exit 0 ({r.stderr.strip()})")
    s = json.load(open(os.path.join(out, "summary.json")))
    ee = s["channels"]["EE_STATE"]
    check(ee == {"messages": 499, "undecodable": 1, "lost": 1, "out_of_order": 0, "skipped": 0, "first_undecodable":
                 f"{log}: event 1499 on EE_STATE: 7 bytes, fewer than a type hash (8)"}, f"EE_STATE counts {ee}")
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
    hostile_part(d, vlog, v)
    bad = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tools", "report", "rig_report.py"),
                          os.path.join(HERE, "test.mk"), out, "--build", BUILD], capture_output=True, text=True)
    check(bad.returncode != 0 and "no LCM event" in bad.stderr, f"a non-log file is refused: {bad.stderr.strip()}")
done("test_rig_report")
