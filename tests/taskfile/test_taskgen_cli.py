#!/usr/bin/python3
"""kinsync-taskgen's command line: usage errors, a bad task file (the parser's message), LCM that
cannot start (in a network namespace without a multicast route, when unshare is allowed), a clean
stop on SIGTERM, and, where lo has its multicast route, a run recorded by lcm-logger on a private
port: message count and rate, sequence numbers, hold poses, and the carry poses read back as task
time (from position and from orientation) against the message stamps."""
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


BUILD = os.environ.get("BUILD", "build")
TASKGEN = os.path.join(BUILD, "rel", "host", "taskgen", "kinsync-taskgen")
CARRY = "host/tasks/carry.json"
sys.dont_write_bytecode = True  # leave no __pycache__ in tools/report
sys.path.insert(0, "tools/report")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from lcm_route import lo_has_route  # noqa: E402
results = []


def check(what, ok, detail=""):
    results.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {what}{'' if ok else ': ' + detail}")


def run(*args, timeout=20):
    return subprocess.run([TASKGEN, *args], capture_output=True, text=True, timeout=timeout)


def usage_errors():
    p = run("--help")
    check("--help: exit 0, usage on stdout", p.returncode == 0 and p.stdout.startswith("usage: kinsync-taskgen"))
    for args, msg in [((), "--task FILE is required"),
                      (("--task",), "--task needs a value"),
                      (("--task", CARRY, "--rate", "0"), "--rate takes a rate in [0.1, 1000] Hz, not '0'"),
                      (("--task", CARRY, "--rate", "abc"), "--rate takes a rate in [0.1, 1000] Hz, not 'abc'"),
                      # published ~13,600 messages a second: its period in us overflowed
                      (("--task", CARRY, "--rate", "1e-300"), "--rate takes a rate in [0.1, 1000] Hz, not '1e-300'"),
                      (("--task", CARRY, "--rate", "1001"), "--rate takes a rate in [0.1, 1000] Hz, not '1001'"),
                      (("--task", CARRY, "--hold", "-1"), "--hold takes a number of seconds in [0, 1e7], not '-1'"),
                      (("--task", CARRY, "--duration", "1e8"), "--duration takes a number of seconds in [0, 1e7], not '1e8'"),
                      (("--task", CARRY, "--bogus", "1"), "unknown option '--bogus'")]:
        p = run(*args)
        check(f"{' '.join(args) or '(no options)'}: exit 2, '{msg}'",
              p.returncode == 2 and p.stderr.startswith(f"kinsync-taskgen: {msg}\n"), p.stderr[:200])


def bad_task_file(tmp):
    path = os.path.join(tmp, "bad.json")
    with open(CARRY) as f:
        text = f.read().replace('"pose_rate": 30', '"pose_rate": -30')
    with open(path, "w") as f:
        f.write(text)
    p = run("--task", path)
    want = f"kinsync-taskgen: {path}: pose_rate: expected a pose rate in [0.1, 1000] (Hz), got -30\n"
    check("bad task file: exit 2 with the parser's message", p.returncode == 2 and p.stderr == want, p.stderr)
    with open(path, "w") as f:  # dual_arm_13 to a C string, once accepted as it
        f.write(text.replace('"pose_rate": -30', '"pose_rate": 30').replace('"dual_arm_13"', '"dual_arm_13\\u0000junk"'))
    p = run("--task", path)
    want = (f"kinsync-taskgen: {path}: robot: expected text without control characters (U+0000..U+001F, U+007F..U+009F: "
            'remove them), got "dual_arm_13\\u0000junk"\n')
    check("a NUL in the robot's name: exit 2 with the parser's message", p.returncode == 2 and p.stderr == want, p.stderr)


def lcm_cannot_start():
    if not shutil.which("unshare") or subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode != 0:
        print("skip LCM without a multicast route: unshare -n not allowed here")
        p = run("--task", CARRY, "--lcm", "nosuchprovider://")
        check("bad LCM URL: exit 1, says LCM cannot start",
              p.returncode == 1 and "kinsync-taskgen: LCM cannot start on 'nosuchprovider://'" in p.stderr, p.stderr)
        return
    p = subprocess.run(["unshare", "-n", TASKGEN, "--task", CARRY], capture_output=True, text=True, timeout=20)
    last = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    ok = (p.returncode == 1 and last.startswith("kinsync-taskgen: LCM cannot start") and
          "LCM needs a multicast route on lo" in last and "ip link set lo multicast on" in last and
          "ip route add 224.0.0.0/4 dev lo" in last)
    check("no multicast route (fresh network namespace): exit 1, the route and both commands named", ok, p.stderr)


def recorded_run(tmp):
    url = f"udpm://239.255.76.67:{7700 + os.getpid() % 200}?ttl=0"
    log = os.path.join(tmp, "taskgen.lcm")
    logger = subprocess.Popen(["lcm-logger", f"--lcm-url={url}", log], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    hold, duration, rate = 0.4, 0.6, 50
    p = run("--task", CARRY, "--hold", str(hold), "--duration", str(duration), "--rate", str(rate), "--lcm", url)
    time.sleep(0.3)
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=10)
    check("recorded run: exit 0, 'done'", p.returncode == 0 and "taskgen: done after" in p.stderr, p.stderr)
    import lcm_log
    msgs, stats, _ = lcm_log.decode(log, BUILD)
    st, ms = stats["OBJECT_POSES"], [m for _, m in msgs["OBJECT_POSES"]]
    n_want = (hold + duration) * rate
    check(f"about {n_want:.0f} messages, none lost/undecodable/out of order ({st})",
          abs(st["messages"] - n_want) <= 3 and st["lost"] == st["undecodable"] == st["out_of_order"] == 0)
    if not ms:
        return
    check("seq 0, 1, 2, ...; source taskgen; one frame, id 0, quality 1",
          [m.seq for m in ms] == list(range(len(ms))) and all(
              m.source == "taskgen" and m.n_frames == 1 and m.frames[0].id == 0 and m.frames[0].quality == 1.0
              for m in ms))
    gaps = [(b.utime - a.utime) / 1e6 for a, b in zip(ms, ms[1:])]
    check(f"mean stamp spacing {sum(gaps) / len(gaps) * 1e3:.2f} ms (1/rate = {1e3 / rate:.0f} ms)",
          abs(sum(gaps) / len(gaps) - 1 / rate) < 0.002 and min(gaps) > 0)
    t0 = ms[0].utime
    worst = 0.0
    for m in ms:
        f = m.frames[0]
        t_run = (m.utime - t0) / 1e6
        tau_p = (f.position[0] + 0.0015) / 0.003               # carry: 3 mm/s along x
        tau_q = 2 * math.asin(-f.orientation[3]) / 0.01         # and 0.01 rad/s about -z
        if t_run < hold - 0.03:
            worst = max(worst, abs(tau_p), abs(tau_q))
        elif t_run > hold + 0.03:
            worst = max(worst, abs(tau_p - tau_q), abs(tau_p - (t_run - hold)))
    check("frame stamps = message stamps (generation time)", all(m.frames[0].stamp_us == m.utime for m in ms))
    check(f"poses: static during the hold, then at the stamps' task time (worst {worst * 1e3:.2f} ms)", worst < 0.005)


def sigterm():
    url = f"udpm://239.255.76.67:{7900 + os.getpid() % 90}?ttl=0"
    p = subprocess.Popen([TASKGEN, "--task", CARRY, "--lcm", url], stderr=subprocess.PIPE, text=True)
    time.sleep(1.3)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=10)
    check("SIGTERM: exit 0, progress line, 'stopped by SIGTERM'",
          p.returncode == 0 and "taskgen: t=1.0 s motion" in err and "stopped by SIGTERM" in err, err)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        usage_errors()
        bad_task_file(tmp)
        lcm_cannot_start()
        if lo_has_route() and shutil.which("lcm-logger"):
            sigterm()
            recorded_run(tmp)
        else:
            print("skip the LCM runs: no multicast route on lo (ip link set lo multicast on; "
                  "ip route add 224.0.0.0/4 dev lo) or no lcm-logger")
    print(f"test_taskgen_cli: {sum(results)} passed, {len(results) - sum(results)} failed")
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
