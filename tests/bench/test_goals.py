#!/usr/bin/python3
"""tools/bench/goals.py on outputs shaped like its four tools' (lines as they print them): the numbers it
reads, the goals it judges met or not, and a clear error naming the file when a tool's line is missing."""
import os
import subprocess
import sys
import tempfile

GOALS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "bench", "goals.py")

HOST = """robot         combination               ours ns       KDL ns ours/KDL
three_arm_15  traditional                  5808         7235     0.80
three_arm_15  subbase                      3474
dual_arm_13   traditional                  1262         6317     0.20
dual_arm_13   subbase                      3545
dual_arm_13   sync                         1515
"""
PIN = """robot           ours ns Pin double ns Pin float ns  ours/Pin-d  ours/Pin-f max |diff|
three_arm_15       6136          3765         3478        1.63        1.76    7.3e-07
dual_arm_13        1944          4680         3888        0.42        0.50    1.5e-07
"""
IMAGE = """method       network  instructions  (SysTick)  est. cycles  est. us at 168 MHz  of 10 ms  of 1 ms
traditional  off             15001      15000        75137                 447      4.5%    44.7%
traditional  on              46203      46196        75687                 451      4.5%    45.1%
subbase      off              9999       9990        67788                 404      4.0%    40.4%
sync         off             18002      18000        80000                 476      4.8%    47.6%
sync / traditional (network off): 1.20 in instructions, 1.06 in estimated cycles
"""
DLS = """dual_arm_13, lambda 0.01, L 0.001 m (carry simulator)
  ks_dls_solve                   5.7e-08             3.3e-07             5.1e-07             1.3e-06             7.9e-07
  chol JJ^T                      8.7e+01             8.2e-03             1.0e+00             4.8e+00             1.0e+02
three_arm_15, lambda 0.01, L 1 m (three_arm_reach simulator)
  ks_dls_solve                   5.7e-08             2.0e-02             5.8e-08             2.5e-06             5.8e-08
"""


def run(files):
    with tempfile.TemporaryDirectory() as d:
        for name, text in files.items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        p = subprocess.run([sys.executable, GOALS, d], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr.replace(d, "DIR")


def row(out, start):
    for line in out.splitlines():
        if line.startswith("| " + start):
            return [c.strip() for c in line.strip("|").split("|")]
    raise AssertionError(f"no row {start!r} in:\n{out}")


def main():
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            failures.append(what)

    files = {"host.txt": HOST, "pinocchio.txt": PIN, "image.txt": IMAGE, "dls.txt": DLS}
    rc, out, err = run(files)
    check(rc == 0, f"runs on complete outputs (rc {rc}, {err.strip()})")
    r = row(out, "dual_arm_13 traditional period, x86 -O2, ours / Pinocchio")
    check(r[1].startswith("0.50 (1944 ns / 3888 ns)") and r[3] == "yes", f"dual arm / Pinocchio float at the bound is met: {r}")
    r = row(out, "three_arm_15 traditional period, x86 -O2, ours / Pinocchio")
    check(r[1].startswith("1.76") and r[3] == "no", f"three arm / Pinocchio float 1.76 is not: {r}")
    r = row(out, "dual_arm_13 traditional period, x86 -O2, ours / KDL")
    check(r[1].startswith("0.20") and r[3] == "yes", f"dual arm / KDL 0.20 is met: {r}")
    r = row(out, "dual_arm_13 traditional period on the STM32F405")
    check(r[1] == "15,001" and r[3] == "no", f"traditional with network off, 15,001 > 15,000: {r}")
    r = row(out, "dual_arm_13 subbase period on the STM32F405")
    check(r[1] == "9,999" and r[3] == "yes", f"sub-base 9,999 <= 10,000: {r}")
    r = row(out, "dual_arm_13 sync period / traditional, x86")
    check(r[1].startswith("1.20 (1515 ns / 1262 ns)") and r[3] == "no", f"sync / traditional 1515 / 1262 = 1.2005 is not met: {r}")
    r = row(out, "dual_arm_13 sync period / traditional on the STM32F405")
    check(r[1] == "1.20" and r[3] == "yes", f"sync / traditional on the image 1.20 is met: {r}")
    r = row(out, "float DLS step")
    check(r[1] == "2.5e-06" and r[3] == "yes", f"worst singular class over both robots, not the near-singular random column: {r}")

    for name in files:
        broken = dict(files)
        broken[name] = "nothing here\n"
        rc, out, err = run(broken)
        check(rc != 0 and f"DIR/{name}" in err, f"{name} without its line: exit {rc}, {err.strip()}")
    rc, out, err = run({k: v for k, v in files.items() if k != "image.txt"})
    check(rc != 0 and "DIR/image.txt" in err, f"a missing file is named: {err.strip()}")

    print(f"{len(failures)} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
