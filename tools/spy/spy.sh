#!/usr/bin/env bash
# make spy: lcm-spy with the project's types (the jar of lcmtypes/lcmtypes.mk) on its class path.
# Starts lcm.spy.Spy directly: Debian's lcm-spy wrapper passes -Xincgc, which Java 17 refuses.
#   tools/spy/spy.sh [lcm-spy options, e.g. --lcm-url=URL]     (BUILD: the build folder, default build)
# Checks first, and says what to do: the jars, a display, and the multicast route LCM needs on lo.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-build}; [[ $build = /* ]] || build=$root/$build
types=$build/lcmtypes/kinsync_lcmtypes.jar
die() { echo "spy: $*" >&2; exit 1; }

command -v java >/dev/null || die "no java: install the Debian packages of tools/deps/debian-packages.txt (make deps)"
for jar in /usr/share/java/lcm.jar /usr/share/java/jchart2d.jar; do
  [ -f "$jar" ] || die "$jar is missing: install liblcm-java and libjchart2d-java (make deps)"
done
[ -f "$types" ] || die "$types is missing: build it with make lcmtypes"

# LCM's default URL, or the one of LCM_DEFAULT_URL / --lcm-url=: its multicast group must route via lo
url=${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667}
for a in "$@"; do case $a in --lcm-url=*) url=${a#--lcm-url=} ;; esac; done
if [[ $url =~ ^udpm://([0-9.]+) ]]; then
  group=${BASH_REMATCH[1]}
  route=$(ip -o route get "$group" 2>/dev/null || true)
  if ! ip -o link show lo | grep -q MULTICAST || [[ $route != *" dev lo "* ]]; then
    die "LCM needs a multicast route on lo (the group $group goes ${route:+via: $route}${route:-nowhere}). As root:
  ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo"
  fi
fi

if [ -z "${DISPLAY:-}" ]; then
  die "no display (DISPLAY is not set): lcm-spy is a window. Run it where there is one (ssh -X, a desktop),
  or under a virtual X server: Xvfb :99 & DISPLAY=:99 make spy (a screenshot: tools/spy/screenshot.sh)"
fi
if [[ $DISPLAY =~ ^:([0-9]+) ]] && [ ! -S "/tmp/.X11-unix/X${BASH_REMATCH[1]}" ]; then
  die "DISPLAY=$DISPLAY but no X server listens there (/tmp/.X11-unix/X${BASH_REMATCH[1]} is missing)"
fi
[ -f "$(dirname "$(readlink -f "$(command -v java)")")/../lib/libawt_xawt.so" ] \
  || die "this Java has no X11 support (headless only): install default-jre (make deps)"

echo "spy: lcm-spy on $url with $types"
exec java -Djava.net.preferIPv4Stack=true -Xmx256m -ea \
  -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$types" lcm.spy.Spy "$@"
