#!/usr/bin/python3
"""kinsync-buscheck on hand-made candump logs: every check it makes passes on a good run and fails on
a run broken in that one way. Frames are packed here with struct from the DBC's layouts (not with
the firmware's codecs). The robot is at the carry task's grasp configuration (tools/sim/scenarios.cpp),
or at its start configuration 0.1 rad away from it for the error checks."""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

BUILD = os.environ.get("BUILD", "build")
BUSCHECK = os.path.join(BUILD, "rel", "tools", "buscheck", "kinsync-buscheck")
GRASP = [-2.0, 1.97, 0.0, -1.76, -0.01, 0.22, 0.01, -0.33, 0.01, 0.47, 0.0, 2.58, -3.14]
START = [q + (0.1 if j % 2 == 0 else -0.1) for j, q in enumerate(GRASP)]  # linksend --print-start
COUNTS_PER_RAD = 2**20 / (2 * math.pi)
RUN, HOLD = 4, 5
DRIVE_SILENT = 1
OE, CW_ENABLE = 0x0627, 0x000F  # statusword Operation Enabled, controlword enable operation


class Log:
    def __init__(self):
        self.t, self.lines = 1000.0, []

    def frame(self, can_id, data):
        self.t += 1e-4
        self.lines.append(f"({self.t:.6f}) vcan0 {can_id:03X}#{data.hex().upper()}")

    def period(self, q, state, silent=0, target=None, cw=CW_ENABLE, reason=0, fault_node=0):
        """One control period: SYNC, a TPDO1 per drive (except node `silent`), RPDO1s, FW_STATUS."""
        self.frame(0x080, b"")
        for j, qj in enumerate(q):
            if j + 1 != silent:
                self.frame(0x180 + j + 1, struct.pack("<Hi", OE, round(qj * COUNTS_PER_RAD)))
        for j, qj in enumerate(target or q):
            self.frame(0x200 + j + 1, struct.pack("<Hi", cw, round(qj * COUNTS_PER_RAD)))
        self.frame(0x6A0, struct.pack("<BBBBI", state, reason, 0b100, fault_node, 0))

    def fault(self, reason, node):
        self.frame(0x6A3, struct.pack("<BBHI", reason, node, 0, 0))


def good_run(q=GRASP):
    log = Log()
    for _ in range(20):
        log.period(q, RUN)
    return log


def silent_run(periods_to_hold=3, move_after=0, shutdown_move=0):
    """Drive 5 goes silent; the HOLD status comes in the periods_to_hold-th period without it."""
    log = good_run()
    for k in range(1, periods_to_hold):
        log.period(GRASP, RUN, silent=5)
    log.fault(DRIVE_SILENT, 5)
    log.period(GRASP, HOLD, silent=5, reason=DRIVE_SILENT, fault_node=5)
    moved = list(GRASP)
    moved[4] += move_after / COUNTS_PER_RAD
    for _ in range(5):
        log.period(GRASP, HOLD, silent=5, target=moved, reason=DRIVE_SILENT, fault_node=5)
    if shutdown_move:  # the disabling RPDO1 at shutdown, at a slightly different measured position
        log.frame(0x205, struct.pack("<Hi", 0x0007, round(GRASP[4] * COUNTS_PER_RAD) + shutdown_move))
    return log


def run(log, *opts):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "candump.log")
        with open(path, "w") as f:
            f.write("\n".join(log.lines) + "\n")
        r = subprocess.run([BUSCHECK, "--log", path, *opts], capture_output=True, text=True)
    return r.returncode, (json.loads(r.stdout) if r.stdout.strip() else {}), r.stderr


results = []


def case(name, log, opts, want_rc, want_failure=None, check=None):
    rc, out, err = run(log, *opts)
    ok = rc == want_rc
    if want_failure is not None:
        ok = ok and any(want_failure in f for f in out.get("failures", []))
    if check is not None:
        ok = ok and check(out)
    results.append(ok)
    print(("ok  " if ok else "FAIL") + f" {name}: exit {rc}, failures {out.get('failures')}" + ("" if ok else f"\n{err}"))


# The grasp configuration is rounded to 0.01 rad: 1-3 mm and 0.011 rad from the targets (the rig's reach ends
# within 0.1 mm), still 10x closer than the start configuration.
case("grasp configuration passes", good_run(), ["--max-pos-err", "0.01", "--max-rot-err", "0.02", "--final-state", "run"], 0,
     check=lambda o: o["periods"] == 20 and o["run_periods"] == 20 and o["drives_enabled"])
case("start configuration is 0.1 rad off", good_run(START), ["--max-pos-err", "0.01"], 1, "position error above bound",
     check=lambda o: min(o["final_pos_err_m"]) > 0.05)
case("wrong final state", good_run(), ["--final-state", "hold"], 1, "last firmware state run")
log = good_run()
log.period(GRASP, RUN, target=GRASP[:3] + [7.0] + GRASP[4:])  # joint 4 beyond its 2 pi limit
case("command outside joint limits", log, [], 1, "outside the joint limits",
     check=lambda o: o["commands_outside_limits"] == 1)
log = Log()
for _ in range(5):
    log.period(GRASP, RUN, silent=9)
case("a drive that never reports", log, [], 1, "never sent its position")
case("hold within 3 periods passes", silent_run(3), ["--silenced", "5", "--hold-within", "3"], 0,
     check=lambda o: o["periods_to_hold"] == 3 and o["silenced_target_moved_counts"] == 0)
case("hold after 4 periods fails", silent_run(4), ["--silenced", "5", "--hold-within", "3"], 1, "HOLD took 4 periods")
case("silenced drive moved after hold", silent_run(3, move_after=50), ["--silenced", "5", "--hold-within", "3"], 1,
     "commanded to move after the HOLD")
case("disabling shutdown RPDO is not a move", silent_run(3, shutdown_move=1), ["--silenced", "5", "--hold-within", "3"], 0)
case("usage error", good_run(), ["--silenced", "5"], 2)
print(f"test_buscheck: {sum(results)} passed, {len(results) - sum(results)} failed")
sys.exit(0 if all(results) else 1)
