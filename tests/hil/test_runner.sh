#!/usr/bin/env bash
# tools/hil/run's verdicts, exit status and summary.json, with a fake vng that
# plays the guest's side of the protocol (the "hil:" console lines and the
# OUT/NAME/status files that tools/hil/guest.sh writes): all pass, one fails,
# a bad results.json, a guest that hangs, one that never boots, vng exiting
# 255. Seconds, no QEMU. tests/hil/test_rig.sh boots the real guest.
set -u
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
ok() { pass=$((pass + 1)); }

mkdir -p "$tmp/venv/bin"
touch "$tmp/vmlinuz-fake"
cat >"$tmp/venv/bin/vng" <<'FAKE'
#!/usr/bin/env bash
# Fake vng: FAKE_MODE = ok | fail2 | badjson | hang | noboot | vng255
while [ $# -gt 0 ]; do
  case $1 in --rwdir) out=$2; shift 2 ;; --exec) cmd=$2; shift 2 ;; *) shift ;; esac
done
eval "set -- $cmd"; shift 5   # bash guest.sh OUT REPO BUILD, then NAME:TIMEOUT...
case $FAKE_MODE in
  noboot) sleep 600; exit 0 ;;
  vng255) echo "virtme-ng: something broke"; exit 255 ;;
esac
echo "hil: guest up"
i=0 failed=0
for spec; do
  i=$((i + 1)); name=${spec%:*}
  echo "hil: begin $i/$# $name"
  [ "$FAKE_MODE" = hang ] && sleep 600
  rc=0; [ "$FAKE_MODE" = fail2 ] && [ $i -eq 2 ] && rc=1
  mkdir -p "$out/$name"
  printf 'exit_status=%s\ntimed_out=0\ntimeout_s=5\nguest_duration_ms=10\nnote=\n' $rc >"$out/$name/status"
  if [ "$FAKE_MODE" = badjson ]; then echo 'frames: 3' >"$out/$name/results.json"
  else echo "{\"frames\": $i}" >"$out/$name/results.json"; fi
  [ $rc -eq 0 ] || failed=1
  echo "hil: end $name rc=$rc"
done
exit $failed
FAKE
chmod +x "$tmp/venv/bin/vng"

# run MODE EXPECTED_EXIT [RUN-OPTIONS...]: tools/hil/run with the fake guest on smoke + fail_selftest
run() {
  local mode=$1 want=$2; shift 2
  out=$tmp/out-$mode
  FAKE_MODE=$mode KS_VENV=$tmp/venv KS_KERNEL=$tmp/vmlinuz-fake \
    tools/hil/run --out "$out" "$@" smoke fail_selftest >"$tmp/$mode.log" 2>&1
  local rc=$?
  if [ $rc -eq "$want" ]; then ok; else bad "$mode: exit status $rc, want $want"; cat "$tmp/$mode.log"; fi
}
# check MODE PYTHON-EXPRESSION: true of d = OUT/summary.json (s = its scenarios by name)
check() {
  /usr/bin/python3 - "$tmp/out-$1/summary.json" "$2" <<'PY' && ok || bad "$1: $2"
import json, sys
d = json.load(open(sys.argv[1]))
s = {x["scenario"]: x for x in d["scenarios"]}
if not eval(sys.argv[2]):
    print(json.dumps(d, indent=2))
    sys.exit(1)
PY
}

run ok 0
check ok 'd["result"] == "pass" and d["passed"] == 2 and d["failed"] == 0 and d["guest"] == "ok"'
check ok 's["smoke"]["results"] == {"frames": 1} and s["fail_selftest"]["results"] == {"frames": 2}'
check ok 'd["boot_s"] is not None and s["smoke"]["exit_status"] == 0 and s["smoke"]["reason"] is None'
[ -f "$tmp/out-ok/smoke/summary.json" ] && ok || bad "ok: no smoke/summary.json"
grep -qx 'hil: 2 passed, 0 failed' "$tmp/ok.log" && ok || bad "ok: no closing tally"

run fail2 1
check fail2 'd["result"] == "fail" and d["passed"] == 1 and d["failed"] == 1 and d["guest"] == "ok"'
check fail2 's["fail_selftest"]["result"] == "fail" and s["fail_selftest"]["reason"] == "exit status 1"'
# --expect-fail: the run passes when that scenario fails, and fails when it passes.
FAKE_MODE=fail2 KS_VENV=$tmp/venv KS_KERNEL=$tmp/vmlinuz-fake tools/hil/run --out "$tmp/out-expect" \
  smoke --expect-fail fail_selftest >"$tmp/expect.log" 2>&1 && ok || { bad "expect-fail: exit status $?"; cat "$tmp/expect.log"; }
FAKE_MODE=ok KS_VENV=$tmp/venv KS_KERNEL=$tmp/vmlinuz-fake tools/hil/run --out "$tmp/out-expect2" \
  smoke --expect-fail fail_selftest >"$tmp/expect2.log" 2>&1
[ $? -eq 1 ] && grep -q 'passed, but it must fail' "$tmp/expect2.log" && ok || { bad "expect-fail passing: want exit 1"; cat "$tmp/expect2.log"; }

run badjson 1
check badjson 's["smoke"]["result"] == "fail" and "results.json" in s["smoke"]["reason"]'

run hang 1 --guest-timeout 3
check hang 'd["guest"] == "guest timed out after 3 s" and d["result"] == "fail"'
check hang 's["smoke"]["reason"] == "guest timed out after 3 s while the scenario ran"'
check hang 's["fail_selftest"]["reason"] == "not run: guest timed out after 3 s"'
[ -f "$tmp/out-hang/fail_selftest/summary.json" ] && ok || bad "hang: no summary.json for the scenario not run"

run noboot 1 --boot-timeout 2
check noboot 'd["guest"].startswith("guest never booted") and d["boot_s"] is None'
check noboot 's["smoke"]["reason"].startswith("not run: guest never booted")'

run vng255 1
check vng255 'd["guest"].startswith("guest never booted (vng exit status 255")'
grep -q 'virtme-ng: something broke' "$tmp/vng255.log" && ok || bad "vng255: guest output not shown"

# usage errors: exit 2, nothing booted
FAKE_MODE=ok KS_VENV=$tmp/venv KS_KERNEL=$tmp/vmlinuz-fake tools/hil/run --out "$tmp/x" no_such_scenario >/dev/null 2>&1
[ $? -eq 2 ] && ok || bad "unknown scenario: want exit 2"
KS_VENV=$tmp/none KS_KERNEL=$tmp/vmlinuz-fake tools/hil/run --out "$tmp/x" smoke 2>"$tmp/novng.log" >/dev/null
[ $? -eq 2 ] && grep -q 'no vng at' "$tmp/novng.log" && ok || bad "missing vng: want exit 2 and a clear message"

echo "test_runner: $pass passed, $fail failed"
[ $fail -eq 0 ]
