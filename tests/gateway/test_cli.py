#!/usr/bin/python3
"""kinsync-gateway's command line, case by case from the table below:
- --help and -h: exit 0, the usage line, every option, the robots and the exit statuses on stdout;
- bad usage: exit 2, one line 'kinsync-gateway: error: ...' naming the option, with the pointer to --help,
  before anything is opened;
- a missing or invalid task file, or one for another robot: exit 2 with the parser's message (file, field,
  expected), without the pointer to --help;
- runtime errors: exit 1, one such line without the pointer: a kernel without CAN (this machine: the
  message must say so) or, on a kernel with CAN, a missing interface.
Runs from the repo root; finds the binary under $BUILD (default build)."""
import os
import socket
import subprocess
import sys
import tempfile

PROG = "kinsync-gateway"
BIN = os.path.join(os.environ.get("BUILD", "build"), "rel", "host", "gateway", PROG)
TASK = "host/tasks/carry.json"
HELP = "(kinsync-gateway --help lists the options)"
BAD_USAGE, BAD_TASK, RUNTIME = "usage", "task", "runtime"


def kernel_has_can():
    try:
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
        return True
    except (OSError, AttributeError):
        return False


def main():
    if not os.access(BIN, os.X_OK):
        print(f"FAIL: no {BIN} (make gateway)")
        return 1
    tmp = tempfile.mkdtemp()
    bad_mu, broken, none, nul = (os.path.join(tmp, n) for n in ("bad_mu.json", "broken.json", "none.json", "nul.json"))
    with open(TASK) as src:
        text = src.read()
    with open(bad_mu, "w") as dst:
        dst.write(text.replace('"mu": 0.02', '"mu": 2'))
    with open(nul, "w") as dst:  # dual_arm_13 to a C string: the message must not end at the NUL
        dst.write(text.replace('"dual_arm_13"', '"dual_arm_13\\u0000junk"'))
    with open(broken, "w") as f:
        f.write('{"name": "x",\n')
    ok = ["--can", "vcan0", "--robot", "dual_arm_13", "--task", TASK]
    # (kind, text the one stderr line must hold, arguments). Kinds: BAD_USAGE exits 2 and points to --help,
    # BAD_TASK exits 2 without the pointer, RUNTIME exits 1 without it.
    cases = [
        (BAD_USAGE, "--can IF is required", []),
        (BAD_USAGE, "--robot NAME is required", ["--can", "vcan0", "--task", TASK]),
        (BAD_USAGE, "--task FILE is required", ["--can", "vcan0", "--robot", "dual_arm_13"]),
        (BAD_USAGE, "unknown option '--bogus'", ok + ["--bogus"]),
        (BAD_USAGE, "unknown option '--help=1'", ["--help=1"]),
        (BAD_USAGE, "unexpected argument 'extra'", ok + ["extra"]),
        (BAD_USAGE, "option --can needs a value", ["--robot", "dual_arm_13", "--task", TASK, "--can"]),
        (BAD_USAGE, "option --task needs a value", ["--can", "vcan0", "--robot", "dual_arm_13", "--task", ""]),
        (BAD_USAGE, "option --lcm needs a value", ok + ["--lcm"]),
        (BAD_USAGE, "--pose-timeout takes a whole number of ms from 1 to 10000, not ''", ok + ["--pose-timeout"]),
        (BAD_USAGE, "--pose-timeout takes a whole number of ms from 1 to 10000, not '0'", ok + ["--pose-timeout", "0"]),
        (BAD_USAGE, "--pose-timeout takes a whole number of ms from 1 to 10000, not '400ms'", ok + ["--pose-timeout", "400ms"]),
        (BAD_USAGE, "unknown robot 'nosuch' (robots: dual_arm_13 three_arm_15)", ["--can", "vcan0", "--robot", "nosuch", "--task", TASK]),
        (BAD_TASK, f"{none}: cannot read", ["--can", "vcan0", "--robot", "dual_arm_13", "--task", none]),
        (BAD_TASK, f"{bad_mu}: firmware.mu: expected a gain mu in (0, 1), got 2", ["--can", "vcan0", "--robot", "dual_arm_13", "--task", bad_mu]),
        (BAD_TASK, broken, ["--can", "vcan0", "--robot", "dual_arm_13", "--task", broken]),
        (BAD_TASK, f'{nul}: robot: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), '
                   'got "dual_arm_13\\u0000junk"', ["--can", "vcan0", "--robot", "dual_arm_13", "--task", nul]),
        (BAD_TASK, "the task is for robot 'dual_arm_13', not --robot three_arm_15", ["--can", "vcan0", "--robot", "three_arm_15", "--task", TASK]),
    ]
    if kernel_has_can():
        print("this kernel has CAN: checking a missing interface")
        cases += [
            (RUNTIME, "no CAN interface 'ksgw-none0'", ["--can", "ksgw-none0", "--robot", "dual_arm_13", "--task", TASK]),
            (RUNTIME, "ip link add ksgw-none0 type vcan", ["--can", "ksgw-none0", "--robot", "dual_arm_13", "--task", "carry"]),
        ]
    else:
        print("this kernel has no CAN (socket(AF_CAN) fails): checking that the message says so")
        cases += [
            (RUNTIME, "cannot open a CAN socket", ok),
            (RUNTIME, "this kernel has no CAN support; run inside the rig (make hil)", ok + ["--autostart"]),
            (RUNTIME, "this kernel has no CAN support", ok + ["--pose-timeout", "400"]),
            (RUNTIME, "this kernel has no CAN support", ["--can", "can0", "--robot", "dual_arm_13", "--task", "carry", "--lcm", "udpm://239.255.76.67:7667?ttl=0"]),
        ]
    fails = []
    for kind, text, args in cases:
        want, pointer = {BAD_USAGE: (2, True), BAD_TASK: (2, False), RUNTIME: (1, False)}[kind]
        r = subprocess.run([BIN] + args, capture_output=True, text=True, timeout=10, stdin=subprocess.DEVNULL)
        what = " ".join([PROG] + args)
        lines = r.stderr.splitlines()
        problems = []
        if r.stdout:
            problems.append(f"stdout not empty: {r.stdout!r}")
        if len(lines) != 1 or not lines[0].startswith(f"{PROG}: error: ") or text not in lines[0]:
            problems.append(f"stderr is not one '{PROG}: error:' line saying {text!r}")
        if (HELP in r.stderr) != pointer:
            problems.append("the pointer to --help belongs to option errors only")
        if r.returncode != want:
            problems.append(f"exit {r.returncode}, want {want}")
        if problems:
            fails.append(f"{what}: {'; '.join(problems)} (stderr: {r.stderr.strip()!r})")
    for h in ("--help", "-h"):
        r = subprocess.run([BIN, h], capture_output=True, text=True, timeout=10)
        need = [f"usage: {PROG} --can IF --robot NAME --task FILE [--lcm URL] [--autostart] [--pose-timeout MS]",
                "dual_arm_13 three_arm_15", "Exit status: 0"]
        need += [f"\n  {o} " for o in ("--can", "--robot", "--task", "--lcm", "--autostart", "--help")]
        need += ["\n  --pose-timeout MS\n"]
        missing = [n for n in need if n not in r.stdout]
        if r.returncode != 0 or r.stderr or missing:
            fails.append(f"{PROG} {h}: exit {r.returncode}, stderr {r.stderr!r}, missing {missing}")
    for f in fails:
        print("FAIL:", f)
    print(f"{len(cases) + 2} checks, {len(fails)} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
