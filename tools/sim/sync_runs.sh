#!/usr/bin/env bash
# make sim's runs beyond the paper's (docs/synchrony.md): every scenario and method with each joint model
# of tools/sim/joint_model.hpp, the dead-time ones on the task files' motions and on smooth ones, and the
# sync method at the peak joint speed the paper's method (subbase+network) used on each dual-arm task.
#   tools/sim/sync_runs.sh SIM OUT     (OUT/results.json, the ideal run, must be there)
set -eu
sim=$1 out=$2
[ -s "$out/results.json" ] || { echo "sync_runs: no $out/results.json (run $sim --out $out first)" >&2; exit 2; }
for joints in lag csp lag-slow-arm csp-slow-arm; do "$sim" --joints "$joints" --out "$out"; done
for joints in csp csp-slow-arm; do "$sim" --joints "$joints" --motion minjerk --out "$out"; done
python3 - "$out/results.json" <<'PY' | while read -r scenario speed; do "$sim" --scenario "$scenario" --combination sync --speed-limit "$speed" --out "$out"; done
import json, sys
for r in json.load(open(sys.argv[1])):
    if r["robot"] == "dual_arm_13" and r["combination"] == "subbase+network":
        print(r["scenario"], "%.4g" % r["metrics"]["synchrony"]["peak_joint_speed"])
PY
