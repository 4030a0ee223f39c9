#!/usr/bin/env bash
# make test's soak: 3 simulated days (60 clock wraps) of the firmware loop under random faults; the
# program checks the invariants every period and exits 1 on the first broken one.
set -euo pipefail
exec "${BUILD:-build}/rel/tests/soak/kinsync-soak" --days 3 --seed "${SOAK_SEED:-1}"
