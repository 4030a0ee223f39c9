#!/usr/bin/python3
"""The lcm-spy check. A log of every kinsync message type on its channel, written by Python lcm
(write_log.py, lcm.EventLog: no network), is read by Java (DecodeTest.java) with lcm.logging.Log
and decoded with the generated classes lcm-spy loads; every field must equal the values Java builds
from the same seed. Then:
- a log with one value changed by one ulp, and a wrong message count, must make DecodeTest fail;
- the log checker (tools/spy/logcheck.sh) passes the good log and, on a log with a seq gap, a
  message of the wrong type, a truncated message and a foreign channel, reports exactly those;
- kinsync-lcmrec (the rig's recorder) refuses bad options (exit 2) and an unwritable log (exit 1), and
  records hostile messages (issue 11's, noise, empty, 200 KB) byte for byte, fed by LCM's file:// provider;
- where lo has the LCM multicast route: the same messages published with Python lcm and recorded
  by lcm-logger pass DecodeTest and the checker too, and kinsync-lcmrec, recording beside it,
  writes the same messages in the same order (else this part says it is skipped).
Runs from the repo root; BUILD (default build) holds the jars and the Python types.
"""
import json
import os
import random
import signal
import struct
import subprocess
import sys
import tempfile
import time

BUILD = os.environ.get("BUILD", "build")
VENV = os.environ.get("KS_VENV") or os.path.join(os.path.expanduser("~"), ".cache", "kinsync", "venv")
PY = os.path.join(VENV, "bin", "python")
TYPES = os.path.join(BUILD, "lcmtypes", "python")
LCMREC = os.path.join(BUILD, "rel", "tools", "lcmrec", "kinsync-lcmrec")
CP = ":".join(["/usr/share/java/lcm.jar", "/usr/share/java/jchart2d.jar",
               os.path.join(BUILD, "lcmtypes", "kinsync_lcmtypes.jar"), os.path.join(BUILD, "tests", "lcmtypes", "classes")])
failures = []


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)


def check(what, ok, out=""):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
        print("  " + out.strip().replace("\n", "\n  "))


def decode_test(log, *args):
    r = run(["java", "-cp", CP, "DecodeTest", log, *args])
    return r.returncode, r.stdout + r.stderr


def logcheck(log, tmp):
    out = os.path.join(tmp, "check.json")
    if os.path.exists(out):
        os.remove(out)
    r = run(["tools/spy/logcheck.sh", "--log", log, "--json", out, "--require", "all"], env=dict(os.environ, BUILD=BUILD))
    return r.returncode, r.stdout + r.stderr, (json.load(open(out)) if os.path.exists(out) else None)


def write_log(path, *args):
    r = run([PY, "tests/lcmtypes/write_log.py", "--types", TYPES, "--out", path, *args])
    if r.returncode != 0:
        sys.exit(f"test_decode: write_log.py failed:\n{r.stdout}{r.stderr}")
    return r.stdout


def events_of(path):
    """(channel, data) of every event of an LCM log but LCM's self-tests, read with the venv's Python lcm."""
    r = run([PY, "-c", "import lcm, sys\nfor e in lcm.EventLog(sys.argv[1], 'r'):\n"
                       " if e.channel != 'LCM_SELF_TEST': print(e.channel, e.data.hex())", path])
    return r.stdout.splitlines() if r.returncode == 0 else None


def lcmrec_errors(tmp):
    for args, code, text in (([], 2, "no log file given"), (["--queue", "0", "x.lcm"], 2, "--queue takes a whole number"),
                             (["--bogus", "x.lcm"], 2, "unknown option --bogus"),
                             ([os.path.join(tmp, "no", "such", "dir.lcm")], 1, "cannot write")):
        r = run([LCMREC, *args])
        check(f"kinsync-lcmrec {' '.join(args) or '(no arguments)'}: exit {code}, says '{text}'",
              r.returncode == code and text in r.stderr, r.stderr)


def lcm_event(number, channel, data):
    """One LCM log event, by the format (docs/lcm.md)."""
    return struct.pack(">IqqII", 0xEDA1DA01, number, 1000 + number, len(channel), len(data)) + channel.encode() + data


def lcmrec_hostile(tmp):
    """kinsync-lcmrec, fed through LCM's log provider (file://, no network), records hostile messages byte
    for byte: issue 11's 24 bytes on OBJECT_POSES, noise on every kinsync channel, an empty message, 200 KB,
    a 63-character channel. It never decodes, so nothing of it can go wrong; the report judges them later."""
    src, out = os.path.join(tmp, "hostile_in.lcm"), os.path.join(tmp, "hostile_rec.lcm")
    r = random.Random(11)
    msgs = [("OBJECT_POSES", bytes.fromhex("5bc2be39fb6c50b3" "0000000000000000" "00000000" "80000000")), ("COMMAND", b""),
            ("EE_STATE", bytes(r.randrange(256) for _ in range(200000))), ("C" * 63, b"x")]
    msgs += [(ch, bytes(r.randrange(256) for _ in range(r.randrange(1, 300))))
             for ch in ("OBJECT_POSES", "COMMAND", "PLANNER_STATUS", "EE_STATE", "JOINT_STATE", "FAULTS") for _ in range(5)]
    with open(src, "wb") as f:
        for i, (ch, data) in enumerate(msgs):
            f.write(lcm_event(i, ch, data))
    rec = subprocess.Popen([LCMREC, "--lcm-url", f"file://{src}?speed=0", out], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 20
    while time.time() < deadline and (not os.path.exists(out) or os.path.getsize(out) < os.path.getsize(src)):
        time.sleep(0.1)  # the same events make a file of the same size
    rec.send_signal(signal.SIGTERM)
    err = rec.communicate(timeout=10)[1]
    got, want = events_of(out), [f"{ch} {data.hex()}" for ch, data in msgs]
    check(f"kinsync-lcmrec records {len(msgs)} hostile messages byte for byte, exit 0",
          rec.returncode == 0 and got == want and f"{len(msgs)} messages in" in err,
          f"{err}\n{len(got or [])} events recorded, {len(want)} sent")


def live_part(tmp):
    route = run(["ip", "-o", "route", "get", "239.255.76.67"]).stdout
    if " dev lo " not in route:
        print("skip live lcm-logger part: no multicast route on lo (ip link set lo multicast on; "
              "ip route add 224.0.0.0/4 dev lo)")
        return
    url = f"udpm://239.255.76.67:{20000 + os.getpid() % 20000}?ttl=0"  # a port of our own
    log = os.path.join(tmp, "live.lcm")
    rec_log = os.path.join(tmp, "live_lcmrec.lcm")
    # the recorder first: each LCM subscriber publishes LCM_SELF_TEST once as it starts, and
    # lcm-logger's log must hold publish.py's messages only
    rec = subprocess.Popen([LCMREC, "--lcm-url", url, rec_log], stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)
    logger = subprocess.Popen(["lcm-logger", "-q", "-f", "--lcm-url=" + url, log], stdout=subprocess.DEVNULL)
    try:
        time.sleep(1.0)
        r = run([PY, "tools/spy/publish.py", "--types", TYPES, "--url", url, "--rate", "50", "--count", "6"])
        check("publish.py on " + url, r.returncode == 0, r.stdout + r.stderr)
        time.sleep(1.0)
    finally:
        logger.send_signal(signal.SIGINT)
        logger.wait(timeout=10)
        rec.send_signal(signal.SIGTERM)
        rec_err = rec.communicate(timeout=10)[1]
    check("kinsync-lcmrec stops on SIGTERM, exit 0, with its count", rec.returncode == 0 and " messages in " in rec_err,
          rec_err)
    same = events_of(rec_log) == events_of(log)
    check("kinsync-lcmrec recorded what lcm-logger did, in order", same and len(events_of(log)) > 0,
          f"lcmrec {len(events_of(rec_log))} events, lcm-logger {len(events_of(log))}")
    rc, out = decode_test(log)
    check("DecodeTest passes a log recorded by lcm-logger", rc == 0, out)
    rc, out, _ = logcheck(log, tmp)
    check("logcheck passes the lcm-logger log", rc == 0, out)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        good = os.path.join(tmp, "good.lcm")
        write_log(good)
        rc, out = decode_test(good)
        check("DecodeTest decodes every field of every type", rc == 0, out)
        rc, out = decode_test(good, "--count", "7")
        check("DecodeTest fails on a missing message", rc == 1 and "6 messages in the log, expected 7" in out, out)

        mut = os.path.join(tmp, "mutated.lcm")
        write_log(mut, "--mutate", "EE_STATE:1")
        rc, out = decode_test(mut)
        check("DecodeTest fails on a value off by one ulp", rc == 1 and "EE_STATE #1 position[0][0]: got" in out, out)

        rc, out, js = logcheck(good, tmp)
        counts = js and all(c["events"] == 6 and c["decoded"] == 6 and c["lost"] == 0 for c in js["channels"].values())
        check("logcheck passes the good log with 6 events per channel", rc == 0 and counts, out)

        bad = os.path.join(tmp, "bad.lcm")
        expect = json.loads(write_log(bad, "--bad").splitlines()[-1])
        rc, out, js = logcheck(bad, tmp)
        got = js and {n: {k: c[k] for k in ("events", "failures", "lost")} for n, c in js["channels"].items()}
        check("logcheck reports the gap, the wrong type, the truncation and the foreign channel",
              rc == 1 and got == expect["channels"] and js["other_channels"] == {"OTHER_CHANNEL": 1},
              f"{out}\nexpected {expect}")
        rc, out, _ = logcheck(os.path.join(tmp, "none.lcm"), tmp)
        check("logcheck exits 2 on a missing log", rc == 2 and "cannot read" in out, out)
        lcmrec_errors(tmp)
        lcmrec_hostile(tmp)
        live_part(tmp)
    print(f"test_decode: {len(failures)} failed" if failures else "test_decode: all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
