#!/usr/bin/env bash
# Runs the kinsync LCM log checker (tools/spy/LogCheck.java) on the jars under ${BUILD:-build}:
#   tools/spy/logcheck.sh --log FILE [--json OUT] [--require all|CHANNEL,...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-build}; [[ $build = /* ]] || build=$root/$build
for jar in /usr/share/java/lcm.jar "$build/lcmtypes/kinsync_lcmtypes.jar" "$build/spy/kinsync_logcheck.jar"; do
  if [ ! -f "$jar" ]; then
    echo "logcheck: $jar is missing: run make deps && make -j2 lcmtypes logcheck" >&2
    exit 2
  fi
done
exec java -cp "/usr/share/java/lcm.jar:$build/lcmtypes/kinsync_lcmtypes.jar:$build/spy/kinsync_logcheck.jar" kinsync.tools.LogCheck "$@"
