#!/usr/bin/python3
"""Judges the fault sweep (tests/hil/fault_sweep.sh) from its record, candump log and LCM log
(tools/report/sweep_table.py): every kind of fault injected, each injection detected within its bound with
its reason on LCM and recovered, no hold nobody injected. Prints the table (markdown) and the injections.

usage: sweep_judge.py --record TSV --candump LOG --lcmlog LOG --rate HZ --silent-periods N --pose-timeout MS
                      [--heartbeat-timeout MS] [--min-injections N] [--repo DIR] [--build DIR] [--json FILE]
(exit 1: a check failed; 2: an input cannot be read)"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "report"))
from candump_log import CandumpError  # noqa: E402
from lcm_log import LogError  # noqa: E402
from sweep_report import markdown  # noqa: E402
from sweep_table import failures, sweep_table  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--record", required=True)
ap.add_argument("--candump", required=True)
ap.add_argument("--lcmlog", required=True)
ap.add_argument("--rate", type=int, required=True)
ap.add_argument("--silent-periods", type=int, required=True)
ap.add_argument("--pose-timeout", type=float, required=True, help="ms")
ap.add_argument("--heartbeat-timeout", type=float, default=350.0, help="ms (the firmware's, docs/firmware.md)")
ap.add_argument("--min-injections", type=int, default=20)
ap.add_argument("--repo", default=os.path.join(HERE, "..", ".."))
ap.add_argument("--build", default="build")
ap.add_argument("--json")
a = ap.parse_args()
try:
    result = sweep_table(a.record, a.candump, a.lcmlog, a.repo, a.build, a.rate, a.silent_periods,
                         a.heartbeat_timeout, a.pose_timeout)
except (OSError, ValueError, LogError, CandumpError) as e:
    print(f"sweep_judge: {e}", file=sys.stderr)
    sys.exit(2)
result["failures"] = failures(result, a.min_injections)
if a.json:
    with open(a.json, "w") as f:
        json.dump(result, f, indent=1)
        f.write("\n")
print(markdown(result))
for r in result["injections"]:
    print(f"#{r['index']} {r['kind']} node {r['node']}: detected {r['detected']}, latency {r['latency_periods']}"
          f" (bound {r['bound_periods']}), recovered {r['recovered']} {'; '.join(r['problems'])}")
for w in result["failures"]:
    print(f"sweep_judge: FAIL {w}", file=sys.stderr)
sys.exit(1 if result["failures"] else 0)
