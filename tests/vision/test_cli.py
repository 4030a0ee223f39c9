#!/usr/bin/python3
"""kinsync-vision's command line: each bad-input case of docs/vision.md gives its message and exit
status (a camera or file that cannot be opened, a calibration file with a missing or wrong field,
a task naming an unknown marker or dictionary, bad options, --show without a usable display, also
on a virtual X server where Xvfb is installed); and, where
lo has its multicast route, a synthetic run recorded by lcm-logger on a private port: messages at
the frame rate, source vision, poses at the task file's start pose (the hold), and a camera
drop-out that publishes nothing for its length."""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib


BUILD = os.environ.get("BUILD", "build")
VISION = os.path.join(BUILD, "rel", "host", "vision", "kinsync-vision")
CAMERA = "host/vision/cameras/synthetic.yaml"
CARRY = "host/tasks/carry.json"
sys.dont_write_bytecode = True  # leave no __pycache__ in tools/report
sys.path.insert(0, "tools/report")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from lcm_route import lo_has_route  # noqa: E402
results = []


def check(what, ok, detail=""):
    results.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {what}{'' if ok else ': ' + detail}")


def run(*args, env=None, timeout=60):
    return subprocess.run([VISION, *args], capture_output=True, text=True, timeout=timeout, env=env)


def expect(what, args, status, message, env=None):
    p = run(*args, env=env)
    # our last line, not the last: OpenCV's video back ends may log their own lines; a source that
    # fails on its first frame does so after the line that starts the run
    ours = [l for l in p.stderr.splitlines() if l.startswith("kinsync-vision: ")]
    check(f"{what}: exit {status}, '{message}'", p.returncode == status and bool(ours) and message in ours[-1],
          f"exit {p.returncode}, stderr {p.stderr[-400:]!r}")


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def bad_sources(tmp):
    expect("no such camera", ["--source", "/dev/video99", "--calibration", CAMERA], 1,
           "kinsync-vision: --source /dev/video99: cannot open the V4L2 camera (/dev/video99)")
    expect("camera index not a number", ["--source", "camera:x", "--calibration", CAMERA], 1,
           "--source camera:x: expected camera:N")
    # said only "stoi"
    expect("camera index beyond V4L2's", ["--source", "camera:99999999999999999999", "--calibration", CAMERA], 1,
           "--source camera:99999999999999999999: expected camera:N with N the camera's index, 0 to 255 (0 for /dev/video0)")
    expect("not a video", ["--source", write(os.path.join(tmp, "notes.mp4"), "not a video\n"), "--calibration", CAMERA], 1,
           f"--source {tmp}/notes.mp4: not a video OpenCV can decode")
    expect("no such file", ["--source", os.path.join(tmp, "none.mp4"), "--calibration", CAMERA], 1,
           f"--source {tmp}/none.mp4: no such file or folder")
    empty = os.path.join(tmp, "empty")
    os.mkdir(empty)
    expect("folder without images", ["--source", empty, "--calibration", CAMERA], 1, f"--source {empty}: no images in this folder")
    # a PNG of 57 bytes claiming 100000x100000 px: cv::imread threw outside any try and the process aborted
    huge = os.path.join(tmp, "huge")
    os.mkdir(huge)
    with open(os.path.join(huge, "a.png"), "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + b"".join(struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
                                             for kind, data in ((b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0, 0, 0)),
                                                                (b"IDAT", zlib.compress(b"\0")), (b"IEND", b""))))
    expect("an image claiming 100000x100000 px", ["--source", huge, "--calibration", CAMERA], 1,
           f"{huge}/a.png: image of 100000x100000 px, but the calibration is for 640x480: calibrate at this size")
    expect("a real source without a calibration", ["--source", "camera:0"], 2, "--source camera:0 needs --calibration FILE")


def bad_calibration(tmp):
    with open(CAMERA) as f:
        text = f.read()
    no_pose = write(os.path.join(tmp, "no_pose.yaml"), text[:text.index("camera_pose:")])
    expect("calibration without camera_pose", ["--calibration", no_pose], 2, f"{no_pose}: camera_pose: missing")
    cut = text.index("camera_matrix:")
    no_k = write(os.path.join(tmp, "no_k.yaml"), text[:cut] + text[text.index("distortion_coefficients:"):])
    expect("calibration without camera_matrix", ["--calibration", no_k], 2, f"{no_k}: camera_matrix: missing")
    f0 = write(os.path.join(tmp, "f0.yaml"), text.replace("data: [ 600., 0., 319.5,", "data: [ 0., 0., 319.5,"))
    expect("calibration with fx 0", ["--calibration", f0], 2, f"{f0}: camera_matrix: focal lengths fx, fy must be > 0")
    # read fx 600 as 255 (uchar) and passed
    dt_u = write(os.path.join(tmp, "dt_u.yaml"), text.replace("dt: d", "dt: u"))
    expect("calibration with dt: u", ["--calibration", dt_u], 2, f"{dt_u}: camera_matrix.dt: expected d or f (the data as doubles or floats), got 'u'")
    expect("no calibration file", ["--calibration", os.path.join(tmp, "none.yaml")], 2, "cannot open the camera calibration file")


def bad_tasks(tmp):
    with open(CARRY) as f:
        task = json.load(f)
    task["vision"]["markers"][0]["id"] = 70
    path = write(os.path.join(tmp, "marker70.json"), json.dumps(task))
    expect("unknown marker", ["--task", path], 2, f"{path}: vision.markers[0].id: marker 70 is not in DICT_4X4_50 (ids 0..49)")
    task["vision"]["markers"][0]["id"] = 1
    task["vision"]["dictionary"] = "DICT_3X3_10"
    path = write(os.path.join(tmp, "dict.json"), json.dumps(task))
    expect("unknown dictionary", ["--task", path], 2, f"{path}: vision.dictionary: expected one of OpenCV's ArUco dictionaries")
    task["vision"]["dictionary"] = "DICT_4X4_50"
    task["robot"] = "dual_arm_13\0junk"  # dual_arm_13 to a C string, once accepted as it
    path = write(os.path.join(tmp, "nul.json"), json.dumps(task))
    expect("a NUL in the robot's name", ["--task", path], 2,
           f'{path}: robot: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), '
           'got "dual_arm_13\\u0000junk"')
    task["robot"] = "dual_arm_13"
    del task["vision"]
    path = write(os.path.join(tmp, "novision.json"), json.dumps(task))
    expect("task without vision", ["--task", path], 2, f"{path}: vision: missing")


def bad_options():
    p = run("--help")
    check("--help: exit 0, usage on stdout", p.returncode == 0 and p.stdout.startswith("usage: kinsync-vision"))
    for args, msg in ((["--detector", "edges"], "--detector takes markers or colour, not 'edges'"),
                      (["--rate", "0"], "--rate takes a rate in [0.1, 1000] Hz, not '0'"),
                      (["--rate", "1e-300"], "--rate takes a rate in [0.1, 1000] Hz, not '1e-300'"),
                      (["--duration", "1e8"], "--duration takes a number of seconds in [0, 1e7], not '1e8'"),
                      (["--dropout", "1:1e8"], "--dropout LEN takes a length in [0, 1e7] s, not '1e8'"),
                      (["--seed", "1.5"], "--seed takes an integer in [0, 4294967295], not '1.5'"),
                      (["--seed", "4294967296"], "--seed takes an integer in [0, 4294967295], not '4294967296'"),
                      (["--occlusion", "2"], "--occlusion takes a fraction in [0, 1], not '2'"),
                      (["--dropout", "3"], "--dropout takes START:LEN (seconds), not '3'"),
                      (["--tracking", "maybe"], "--tracking takes on or off, not 'maybe'"),
                      (["--smooth", "1"], "--smooth takes on or off, not '1'"),
                      (["--frobnicate", "1"], "unknown option '--frobnicate'"),
                      (["--task"], "--task needs a value")):
        expect(" ".join(args), args, 2, "kinsync-vision: " + msg)
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    expect("--show without a display", ["--show"], 2, "--show needs a display ($DISPLAY is not set)", env=env)
    # an unusable $DISPLAY: Qt aborted the process instead of this exit 2
    n = next(n for n in range(54321, 60000) if not os.path.exists(f"/tmp/.X11-unix/X{n}") and not os.path.exists(f"/tmp/.X{n}-lock"))
    expect("--show on a display without a server", ["--show"], 2,
           f"--show needs a display ($DISPLAY ':{n}': no X server to connect to there, or this user may not)", env={**env, "DISPLAY": f":{n}"})
    expect("--show on a display name that is none", ["--show"], 2, "--show needs a display ($DISPLAY 'nowhere' is not a display name like :0)",
           env={**env, "DISPLAY": "nowhere"})


def show_on_xvfb():
    """--show on a virtual X server: a screen it lacks is refused (exit 2), its screen 0 passes the check
    (LCM, which comes next, is made to fail: exit 1 says the display was fine)."""
    if not shutil.which("Xvfb"):
        print("skip --show on Xvfb: no Xvfb")
        return
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-nolisten", "tcp", "-screen", "0", "640x480x24"], pass_fds=(w,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        display = ":" + f.readline().strip()
    try:
        check(f"Xvfb started ({display})", display != ":")
        env = {**os.environ, "DISPLAY": display + ".7"}
        expect("--show on a screen the X server lacks", ["--show"], 2,
               f"--show needs a display ($DISPLAY '{display}.7': that X server has no such screen)", env=env)
        env["DISPLAY"] = display
        expect("--show on Xvfb's screen: past the display check", ["--show", "--lcm", "nosuchprovider://"], 1,
               "LCM cannot start on 'nosuchprovider://'", env=env)
        if lo_has_route():
            p = run("--show", "--duration", "1", "--lcm", f"udpm://239.255.76.67:{7300 + os.getpid() % 200}?ttl=0", env=env)
            check("--show on Xvfb: its window for 1 s, exit 0", p.returncode == 0 and "stopping after" in p.stderr, p.stderr[-300:])
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)


def recorded_run(tmp):
    url = f"udpm://239.255.76.67:{7500 + os.getpid() % 200}?ttl=0"
    log = os.path.join(tmp, "vision.lcm")
    logger = subprocess.Popen(["lcm-logger", f"--lcm-url={url}", log], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    video = os.path.join(tmp, "run.avi")
    # 3 s of the hold (the object at its start pose), no frames from 1.0 to 1.5 s
    p = run("--hold", "10", "--duration", "3", "--rate", "20", "--dropout", "1.0:0.5", "--lcm", url, "--record", video)
    time.sleep(0.3)
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=10)
    check("recorded run: exit 0, status lines, 'stopping after 50 frames'",
          p.returncode == 0 and "fps | latency" in p.stderr and "stopping after 50 frames" in p.stderr, p.stderr[-600:])
    check("--record wrote a video", os.path.exists(video) and os.path.getsize(video) > 10000)
    import lcm_log
    msgs, stats, _ = lcm_log.decode(log, BUILD)
    st, ms = stats["OBJECT_POSES"], [m for _, m in msgs["OBJECT_POSES"]]
    check(f"50 messages (3 s at 20 Hz, 0.5 s dropped), none lost ({st})", st["messages"] == 50 and st["lost"] == 0)
    if not ms:
        return
    check("source vision, frame 0, quality in (0, 1]", all(m.source == "vision" and m.n_frames == 1 and m.frames[0].id == 0
                                                          and 0 < m.frames[0].quality <= 1 for m in ms))
    stamps = [m.frames[0].stamp_us for m in ms]
    gaps = [(b - a) / 1e6 for a, b in zip(stamps, stamps[1:])]
    check(f"one gap of the drop-out, 0.55 s (largest {max(gaps):.3f} s), else 0.05 s",
          abs(max(gaps) - 0.55) < 0.002 and sorted(gaps)[-2] < 0.052)
    with open(CARRY) as f:
        start = json.load(f)["frames"][0]["start"]["position"]
    worst = max(sum((m.frames[0].position[i] - start[i]) ** 2 for i in range(3)) ** 0.5 for m in ms)
    check(f"every pose within 3 mm of the task file's start position (worst {worst * 1e3:.2f} mm)", worst < 0.003)
    check("latency: utime after the capture stamp, within 100 ms", all(0 <= m.utime - m.frames[0].stamp_us < 100000 for m in ms))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        bad_sources(tmp)
        bad_calibration(tmp)
        bad_tasks(tmp)
        bad_options()
        show_on_xvfb()
        if lo_has_route() and shutil.which("lcm-logger"):
            recorded_run(tmp)
        else:
            print("skip the recorded run: lo has no multicast route or lcm-logger is missing")
    print(f"{sum(results)} of {len(results)} checks passed")
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
