#!/usr/bin/env bash
# The rig for real: ONE guest boot runs every scenario of $HIL_SCENARIOS (make exports it;
# default smoke) and the rig's self-tests fail_selftest (exits 1) and hang_selftest (outlives its
# 3 s limit) as expected failures, into $BUILD/hil/. Checks the exit status and summary.json:
# every scenario passed, smoke's frames all seen, the LCM scenarios' logs decoded by the Java classes
# lcm-spy loads (tools/spy/logcheck.sh), the MCU image (QEMU build, --image) was the firmware on
# the bus of the image_* scenarios (and its watchdog reset it and said so), the fault sweep's table in
# the rig report of its run (build/hil/fault_sweep/report/), the self-tests failed for their own reasons.
# (That a failing scenario makes tools/hil/run exit 1 is checked by test_runner.sh.)
set -u
cd "$(dirname "$0")/../.." || exit 1
build=${BUILD:-build}
scenarios=${HIL_SCENARIOS:-smoke}
out=$build/hil

# shellcheck disable=SC2086  # the scenario list is words
tools/hil/run --build "$build" --out "$out" --image "$build/fw/kinsync-stm32f405-qemu.elf" $scenarios \
  --expect-fail fail_selftest --expect-fail hang_selftest
rc=$?

/usr/bin/python3 - "$out" "$rc" $scenarios <<'PY'
import json, os, sys
out, rc, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
fails, passed = [], 0
def check(ok, what):
    global passed
    print(("ok  " if ok else "FAIL") + " " + what)
    if ok:
        passed += 1
    else:
        fails.append(what)

d = json.load(open(os.path.join(out, "summary.json")))
s = {x["scenario"]: x for x in d["scenarios"]}
check(rc == 0, f"tools/hil/run exit status 0 (got {rc})")
check(d["guest"] == "ok", f"guest ran to the end ({d['guest']})")
check(d["result"] == "pass", "summary.json result pass")
for n in names:
    check(s[n]["result"] == "pass", f"scenario {n} passed ({s[n]['reason']})")
    check(os.path.isfile(os.path.join(out, n, "summary.json")), f"{out}/{n}/summary.json written")
    check(os.path.isfile(os.path.join(out, n, "candump.log")), f"{out}/{n}/candump.log written")
if "smoke" in names:
    r = s["smoke"]["results"]
    check(r.get("frames_sent") == 21 and r.get("frames_seen") == 21, f"smoke: 21 frames sent and seen ({r})")
    check(r.get("cansend_frame_seen") is True and r.get("lcm_route") is True, "smoke: cansend frame seen, LCM route on lo")
    dump = os.path.join(out, "smoke", "candump.log")
    lines = open(dump).readlines() if os.path.isfile(dump) else []
    check(sum(1 for line in lines if "#" in line) == 21, "smoke: candump.log holds the 21 frames")
# the LCM scenarios' logs, decoded by the Java classes lcm-spy loads (tools/spy/logcheck.sh)
import subprocess
for n in names:
    log = os.path.join(out, n, "run.lcmlog")
    if n.startswith("lcm_") or n == "image_carry":
        r = subprocess.run(["tools/spy/logcheck.sh", "--log", log, "--json", os.path.join(out, n, "logcheck.json"),
                            "--require", "OBJECT_POSES,PLANNER_STATUS,EE_STATE,JOINT_STATE"],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"{n}: the Java classes decode the LCM log, nothing lost ({r.stdout.strip().splitlines()[-1:]})")
if "fault_sweep" in names:   # its table in the rig report of its run, on the host (matplotlib)
    sd = os.path.join(out, "fault_sweep")
    r = subprocess.run(["/usr/bin/python3", "tools/report/rig_report.py", os.path.join(sd, "run.lcmlog"),
                        os.path.join(sd, "report"), "--build", os.path.dirname(out), "--title", "fault sweep",
                        "--sweep", os.path.join(sd, "fault_sweep.json")], capture_output=True, text=True)
    page = os.path.join(sd, "report", "index.html")
    check(r.returncode == 0 and "<h2>Fault sweep</h2>" in open(page).read(),
          f"fault_sweep: the rig report with the sweep's table ({page}; {r.stderr.strip()[-200:]})")
img = d.get("image") or {}
check(img.get("boots", 0) >= 1 and "no RCC (an emulator)" in (img.get("first_boot") or ""),
      f"the MCU image booted in qemu-system-arm ({img.get('first_boot')})")
for n in names:
    if n.startswith("image_"):
        r = s[n]["results"]
        check((r.get("image_frames_from") or 0) > 100 and (r.get("image_frames_to") or 0) > 100
              and r.get("posix_firmware_processes") == 0,
              f"{n}: the image was the firmware on the bus ({r.get('image_frames_from')} frames from it, "
              f"{r.get('image_frames_to')} to it, {r.get('posix_firmware_processes')} posix firmware processes)")
if "image_watchdog" in names:
    r = s["image_watchdog"]["results"]
    check("loop watchdog: the main loop stopped" in (r.get("watchdog_boot") or ""),
          f"image_watchdog: the reboot reports the loop watchdog ({r.get('watchdog_boot')})")
f = s["fail_selftest"]
check(f["result"] == "fail" and f["exit_status"] == 1 and f["as_expected"], "fail_selftest failed with exit status 1")
check((f["reason"] or "").startswith("deliberate failure"), f"fail_selftest reason is its own ({f['reason']})")
check(f["results"].get("frames_sent") == 1, "fail_selftest results.json read")
h = s["hang_selftest"]
# its 3 s, scaled by the guest's slowdown as guest.sh scales it (per mille, rounded up)
limit = (3 * round(d["slowdown"] * 1000) + 999) // 1000
check(h["result"] == "fail" and h["reason"] == f"scenario timed out after {limit} s",
      f"hang_selftest timed out after its {limit} s ({h['reason']})")
print(f"boot {d['boot_s']} s, total {d['total_s']} s")
print(f"test_rig: {passed} passed, {len(fails)} failed")
sys.exit(1 if fails else 0)
PY
