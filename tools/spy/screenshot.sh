#!/usr/bin/env bash
# Redoes the lcm-spy screenshot of docs/lcm.md: a virtual X server (Xvfb), lcm-spy with the project's
# jar (tools/spy/spy.sh), and tools/spy/publish.py sending every kinsync type at 10 Hz on an LCM URL of
# its own (--stride 3: arrays of one length, which lcm-spy's views draw whole); opens PLANNER_STATUS's
# detail view and captures the screen.
#   tools/spy/screenshot.sh [OUT.png]       (default docs/img/lcm-spy.png; BUILD: default build)
# Needs make lcmtypes, the venv of make deps, and the LCM multicast route on lo. Not part of make test.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
out=${1:-docs/img/lcm-spy.png}
build=${BUILD:-build}
py=${KS_VENV:-$HOME/.cache/kinsync/venv}/bin/python
die() { echo "screenshot: $*" >&2; exit 1; }
for c in Xvfb xwd xwdtopnm pnmtopng xdotool; do
  command -v $c >/dev/null || die "no $c: install the Debian packages of tools/deps/debian-packages.txt (make deps)"
done
"$py" -c 'import lcm' 2>/dev/null || die "no Python lcm in $py: run make deps"
[ -f "$build/lcmtypes/python/.stamp" ] || die "no generated Python types: run make lcmtypes"

n=90; while [ -e /tmp/.X11-unix/X$n ] || [ -e /tmp/.X$n-lock ]; do n=$((n + 1)); done
export DISPLAY=:$n
url="udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0"
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; kill -CONT "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT

Xvfb "$DISPLAY" -screen 0 800x900x24 -nolisten tcp >"$tmp/xvfb.log" 2>&1 & pids+=($!)
for _ in $(seq 50); do [ -S /tmp/.X11-unix/X$n ] && break; sleep 0.1; done
[ -S /tmp/.X11-unix/X$n ] || die "Xvfb did not start on $DISPLAY: $(cat "$tmp/xvfb.log")"
"$py" tools/spy/publish.py --types "$build/lcmtypes/python" --url "$url" --rate 10 --stride 3 >"$tmp/publish.log" 2>&1 & pub=$!; pids+=($pub)
BUILD=$build tools/spy/spy.sh --lcm-url="$url" >"$tmp/spy.log" 2>&1 & spy=$!; pids+=($spy)

# window ids by exact title, waiting up to 30 s; fails if lcm-spy ended
window() {
  for _ in $(seq 300); do
    w=$(xdotool search --name "^$1\$" 2>/dev/null | head -1) && [ -n "$w" ] && { echo "$w"; return; }
    kill -0 $spy 2>/dev/null || die "lcm-spy ended: $(grep -v -e ClassDiscoverer -e '^ *jar:' -e '^ *class:' "$tmp/spy.log")"
    sleep 0.1
  done
  die "no window '$1' after 30 s (lcm-spy log: $tmp/spy.log)"
}
main=$(window "LCM Spy")
sleep 1
xdotool windowsize "$main" 800 150
sleep 4   # every channel has arrived and the table is sorted by name: PLANNER_STATUS is the last of six rows
# lcm-spy's Swing code races with its LCM thread while a view opens (a message then counts as
# undecodable): the publisher pauses meanwhile
kill -STOP $pub
xdotool mousemove 60 107 click --repeat 2 --delay 80 1
detail=$(window PLANNER_STATUS)
xdotool windowmove "$detail" 0 155 windowsize "$detail" 800 745
sleep 1
kill -CONT $pub
sleep 8   # some history for the plots
mkdir -p "$(dirname "$out")"
xwd -root -silent | xwdtopnm 2>/dev/null | pnmtopng >"$out"
echo "screenshot: $out"
