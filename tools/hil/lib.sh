# Helpers for rig scenarios (tests/hil/NAME.sh); see docs/rig.md.
# A scenario starts with:   . "$REPO/tools/hil/lib.sh"
#
# The rig runs each scenario inside the guest with
#   OUT    this scenario's output folder (host-visible; write everything here)
#   CAN    the CAN interface, a fresh vcan0 (candump -L logs it to $CANDUMP, in the guest's
#          tmpfs while the scenario runs; the rig copies it to $OUT/candump.log afterwards)
#   REPO   repository root (read-only in the guest)
#   BUILD  build folder (read-only in the guest): run the binaries under it
# and the working directory is $REPO. Exit 0 = pass, anything else = fail.
#
#   hil_start NAME CMD...     start CMD in the background, output to $(hil_log NAME) (tmpfs; copied
#                             to $OUT/NAME.log when the script exits)
#   hil_run NAME CMD...       run CMD in the foreground, output to $(hil_log NAME); returns its status
#   hil_scaled S              S s scaled by this guest's speed (every S below is scaled so)
#   hil_wait NAME [S]         wait (up to S s, default 30) for NAME to exit; returns its status (124: still running)
#   hil_stop NAME [S]         SIGTERM, then SIGKILL after S s (default 5); returns its status (143 = died of SIGTERM)
#   hil_running NAME          true while NAME runs
#   hil_signal NAME SIG       send signal SIG (STOP, CONT, KILL...) to NAME; hil_wait reaps a killed one
#   hil_pid NAME              NAME's process id
#   hil_wait_log NAME ERE [S] wait (default 10 s) until NAME's log has a line matching ERE
#   hil_frames [ERE]          frames in $CANDUMP so far (matching ERE, e.g. ' 123#')
#   hil_wait_frames N [ERE] [S]  wait (default 10 s) until hil_frames [ERE] >= N
#   hil_result KEY VALUE      record a result in $OUT/results.json (VALUE: kept as JSON when it is
#                             a number, true/false/null, "...", [...] or {...}; else a string)
#   hil_check WHAT CMD...     run CMD; if it fails, hil_fail "WHAT"
#   hil_fail WHY              record result "reason", say WHY, exit 1
# Processes started with hil_start and still running when the scenario exits
# get SIGTERM (then SIGKILL); the rig also ends the scenario's whole process
# group afterwards.

: "${OUT:?OUT not set: scenarios run under tools/hil/run}"
: "${CAN:=vcan0}"
: "${CANDUMP:=$OUT/candump.log}"
# Process logs go to a folder next to $CANDUMP (the guest's tmpfs: a process writing its log over
# 9p can stall long enough to miss a control period) and are copied to $OUT when the script exits.
HIL_LOGS=${CANDUMP%/*}/${HIL_SCENARIO:-scenario}.logs
mkdir -p "$HIL_LOGS"
hil_log() { echo "$HIL_LOGS/$1.log"; }   # hil_log NAME: where NAME's output is while the script runs
# hil_scaled S: S whole seconds on this guest, S x HIL_SLOW_PM / 1000 (its speed, tools/hil/guest.sh). The
# waits below scale their limits with it; a scenario's assertions (periods, frames) never do.
hil_scaled() { echo $(( (${1%.*} * ${HIL_SLOW_PM:-1000} + 999) / 1000 )); }
declare -A _hil_pid=() _hil_t0=()

_hil_alive() {   # PID is running (a zombie counts as gone)
  local st
  { st=$(<"/proc/$1/stat"); } 2>/dev/null || return 1
  st=${st##*) }      # the state follows "(comm) "
  [ "${st%% *}" != Z ]
}

hil_start() {
  local name=$1; shift
  "$@" >"$(hil_log "$name")" 2>&1 </dev/null &
  _hil_pid[$name]=$! _hil_t0[$name]=$EPOCHREALTIME
  echo "hil_start $name (pid $!): $*"
}

hil_run() {
  local name=$1; shift
  echo "hil_run $name: $*"
  "$@" >"$(hil_log "$name")" 2>&1 </dev/null
}

hil_running() {
  local pid=${_hil_pid[$1]:-}
  [ -n "$pid" ] && _hil_alive "$pid"
}

hil_pid() {
  local pid=${_hil_pid[$1]:-}
  [ -n "$pid" ] || { echo "hil_pid: no process $1" >&2; return 127; }
  echo "$pid"
}

hil_signal() {
  local pid=${_hil_pid[$1]:-}
  [ -n "$pid" ] || { echo "hil_signal: no process $1" >&2; return 127; }
  kill -"$2" "$pid" && echo "hil_signal $1 (pid $pid): SIG$2"
}

hil_wait() {
  local name=$1 limit pid=${_hil_pid[$1]:-} i rc
  limit=$(hil_scaled "${2:-30}")
  [ -n "$pid" ] || { echo "hil_wait: no process $name" >&2; return 127; }
  for ((i = 0; i < limit * 10; i++)); do
    _hil_alive "$pid" || break
    sleep 0.1
  done
  _hil_alive "$pid" && return 124
  wait "$pid"; rc=$?
  unset "_hil_pid[$name]"
  echo "hil_wait $name: exit status $rc"
  return $rc
}

_hil_cpu() {   # _hil_cpu NAME PID: ", cpu U s of W s, S switches/s" (CPU time, wall time, context switches)
  local st hz sw
  { st=$(<"/proc/$2/stat"); } 2>/dev/null || return 0
  hz=$(getconf CLK_TCK)
  st=(${st##*) })    # fields from the state on: utime and stime are the 12th and 13th
  sw=$(awk '/^(non)?voluntary_ctxt_switches/ { n += $2 } END { print n + 0 }' "/proc/$2/status" 2>/dev/null)
  awk -v u="${st[11]}" -v s="${st[12]}" -v hz="$hz" -v sw="$sw" -v t0="${_hil_t0[$1]}" -v t1="$EPOCHREALTIME" \
    'BEGIN { printf ", cpu %.1f s of %.1f s, %.0f switches/s", (u + s) / hz, t1 - t0, sw / (t1 - t0) }'
}

hil_stop() {
  local name=$1 limit pid=${_hil_pid[$1]:-} i rc cpu
  limit=$(hil_scaled "${2:-5}")
  [ -n "$pid" ] || { echo "hil_stop: no process $name" >&2; return 127; }
  cpu=$(_hil_cpu "$name" "$pid")
  kill -TERM "$pid" 2>/dev/null
  for ((i = 0; i < limit * 10; i++)); do
    _hil_alive "$pid" || break
    sleep 0.1
  done
  if _hil_alive "$pid"; then
    echo "hil_stop $name: still running after ${limit} s, SIGKILL"
    kill -KILL "$pid" 2>/dev/null
  fi
  wait "$pid"; rc=$?
  unset "_hil_pid[$name]"
  echo "hil_stop $name: exit status $rc$cpu"
  return $rc
}

hil_wait_log() {
  local name=$1 re=$2 limit i
  limit=$(hil_scaled "${3:-10}")
  for ((i = 0; i <= limit * 10; i++)); do
    grep -Eq -- "$re" "$(hil_log "$name")" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "hil_wait_log $name: no line matching '$re' after ${limit} s" >&2
  return 1
}

hil_frames() {
  if [ $# -eq 0 ]; then
    grep -c '#' "$CANDUMP" 2>/dev/null || true
  else
    grep -Ec -- "$1" "$CANDUMP" 2>/dev/null || true
  fi
}

hil_wait_frames() {
  local want=$1 re=${2:-#} limit i
  limit=$(hil_scaled "${3:-10}")
  for ((i = 0; i <= limit * 10; i++)); do
    [ "$(hil_frames "$re")" -ge "$want" ] && return 0
    sleep 0.1
  done
  echo "hil_wait_frames: $(hil_frames "$re") frames matching '$re' after ${limit} s, wanted $want" >&2
  return 1
}

# Results are kept as KEY<TAB>JSON lines in $OUT/.results and written out
# whole to $OUT/results.json on every call (pure bash: python3 takes ~1 s to
# start in the guest).
_hil_json() {   # VALUE as JSON: kept when it looks like JSON, else a string
  local v=$1
  if [[ $v =~ ^-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?$ || $v == true || $v == false || $v == null \
        || $v == \{*\} || $v == \[*\] || $v == \"*\" ]]; then
    printf '%s' "${v//$'\n'/ }"
    return
  fi
  v=${v//\\/\\\\}; v=${v//\"/\\\"}
  v=${v//$'\n'/\\n}; v=${v//$'\t'/\\t}; v=${v//$'\r'/\\r}
  printf '"%s"' "$v"
}

hil_result() {
  local key=$1 value k v sep="" tmp
  [[ $key =~ ^[A-Za-z_][A-Za-z0-9_.-]*$ ]] || { echo "hil_result: bad key '$key'" >&2; return 2; }
  value=$(_hil_json "$2")
  tmp=$OUT/.results.tmp
  touch "$OUT/.results"
  {
    while IFS=$'\t' read -r k v; do          # replace KEY in place, or append it
      if [ "$k" = "$key" ]; then printf '%s\t%s\n' "$key" "$value"; key=""; else printf '%s\t%s\n' "$k" "$v"; fi
    done <"$OUT/.results"
    [ -z "$key" ] || printf '%s\t%s\n' "$key" "$value"
  } >"$tmp"
  mv "$tmp" "$OUT/.results"
  {
    printf '{'
    while IFS=$'\t' read -r k v; do
      printf '%s\n  "%s": %s' "$sep" "$k" "$v"; sep=,
    done <"$OUT/.results"
    printf '\n}\n'
  } >"$tmp"
  mv "$tmp" "$OUT/results.json"
  echo "hil_result $1 = $value"
}

hil_fail() {
  echo "FAIL: $*" >&2
  hil_result reason "$*"
  exit 1
}

hil_check() {
  local what=$1; shift
  "$@" || hil_fail "$what"
  echo "ok: $what"
}

_hil_cleanup() {
  local name
  cp "$HIL_LOGS"/*.log "$OUT"/ 2>/dev/null   # first too: a guest too slow to stop everything in time leaves them
  for name in "${!_hil_pid[@]}"; do
    hil_running "$name" && hil_stop "$name" 3 >/dev/null
  done
  cp "$HIL_LOGS"/*.log "$OUT"/ 2>/dev/null && rm -rf "$HIL_LOGS"
  return 0
}
trap '_hil_cleanup 2>/dev/null' EXIT
