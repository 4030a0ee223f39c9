#!/usr/bin/python3
"""Both STM32F405 images boot in QEMU's netduinoplus2 (an STM32F405 without RCC, GPIO or bxCAN
models), USART1 on a socket QEMU waits for (wait=on: no line is lost before we listen).

kinsync-stm32f405 (bxCAN): the boot line must say what QEMU gives (no RCC: an emulator, run as at
168 MHz), then bxCAN1 cannot initialise (QEMU has no CAN controller, as a board without
transceiver) and the image says so once a second: the third of those lines 1 to 6 s after the first
(a period from a wrong clock would be ten times off).

kinsync-stm32f405-qemu (SLCAN on USART1): boot line, robot, bus and rate; no frame before the host
opens the channel; slcand's "C", "S8", "O" answered with CR each; then the app configures the
drives: NMT reset communication first, then expedited SDO requests to node 1 (aborted when
unanswered), each line well formed SLCAN; with no drive answering, the configuration fails on node 1 (SDO timeouts, retries)
and the status line says so. Finds the images under $BUILD (default build)."""
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time

BUILD = os.environ.get("BUILD", "build")
FRAME = re.compile(r"^t([0-9A-F]{3})([0-8])([0-9A-F]*)$")
BOOT = "kinsync-stm32f405: boot (reset: none recorded; clock: no RCC (an emulator), 168 MHz)"
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


class Board:
    """One image in qemu-system-arm, its USART1 on a unix socket; lines split at CR."""

    def __init__(self, elf):
        self.dir = tempfile.mkdtemp(prefix="kinsync-img-test-")
        sock = os.path.join(self.dir, "usart1")
        self.qemu = subprocess.Popen(
            ["qemu-system-arm", "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
             "-serial", f"unix:{sock},server=on,wait=on", "-kernel", elf],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        self.s = socket.socket(socket.AF_UNIX)
        for _ in range(100):
            try:
                self.s.connect(sock)
                break
            except OSError:
                time.sleep(0.05)
        self.s.settimeout(0.1)
        self.buf = b""
        self.lines = []  # (time, line)

    def read(self, seconds, until=None):
        """Reads for up to seconds, or until until(line) is true; returns the new lines."""
        new, end = [], time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                data = self.s.recv(4096)
            except socket.timeout:
                continue
            if not data:
                break
            self.buf += data
            while b"\r" in self.buf:
                raw, self.buf = self.buf.split(b"\r", 1)
                line = raw.decode("ascii", "replace").strip("\n")
                self.lines.append((time.monotonic(), line))
                new.append(line)
                if until and until(line):
                    return new
        return new

    def close(self):
        self.qemu.kill()
        self.qemu.wait()
        shutil.rmtree(self.dir, ignore_errors=True)


def bxcan_image():
    b = Board(os.path.join(BUILD, "fw", "kinsync-stm32f405.elf"))
    try:
        why = "kinsync-stm32f405: bxCAN1 did not initialise (no transceiver, or CAN RX not recessive)"
        lines = b.read(15, until=lambda l: sum(1 for _, x in b.lines if x == why) >= 3)
        check(lines[:1] == [BOOT], f"bxCAN image: boot line {lines[:1]}")
        t = [at for at, x in b.lines if x == why]
        check(len(t) >= 3, f"bxCAN image: says '{why}' once a second ({len(t)} times in 15 s)")
        if len(t) >= 3:
            check(1.0 <= t[2] - t[0] <= 6.0, f"bxCAN image: 200 periods of 100 Hz in {t[2] - t[0]:.1f} s")
    finally:
        b.close()


def slcan_image():
    b = Board(os.path.join(BUILD, "fw", "kinsync-stm32f405-qemu.elf"))
    try:
        lines = b.read(10, until=lambda l: "waiting for the host" in l)
        check(lines[:1] == [BOOT], f"QEMU image: boot line {lines[:1]}")
        check(any(re.fullmatch(r"kinsync-stm32f405: dual_arm_13 on SLCAN on USART1 at \d+ Hz", x) for x in lines),
              f"QEMU image: robot, bus and rate ({lines[1:2]})")
        check(lines[-1:] == ["kinsync-stm32f405: waiting for the host to open the channel"],
              f"QEMU image: waits for the channel ({lines[-1:]})")
        quiet = b.read(1.0)
        check(not [x for x in quiet if x.startswith("t")], f"QEMU image: no frame while closed ({quiet[:3]})")
        b.s.sendall(b"C\rS8\rO\r")
        lines = b.read(20, until=lambda l: "reason config_failed" in l)
        check(lines[:3] == ["", "", ""], f"QEMU image: C, S8, O answered with CR each ({lines[:3]})")
        frames = [x for x in lines if x.startswith("t")]
        bad = [x for x in frames if not FRAME.match(x) or len(FRAME.match(x).group(3)) != 2 * int(x[4])]
        check(frames and not bad, f"QEMU image: {len(frames)} frames, all well formed SLCAN ({bad[:3]})")
        check(frames[:1] == ["t00028200"], f"QEMU image: first frame NMT reset communication, all nodes ({frames[:1]})")
        sdo = [x for x in frames[1:] if x.startswith("t6018")]
        commands = sorted({x[5:7] for x in sdo})
        check(len(sdo) >= 2 and "80" in commands and all(c in ("2F", "2B", "23", "40", "80") for c in commands),
              f"QEMU image: SDO requests to node 1, each unanswered one aborted (80) (command bytes {commands})")
        check(any("state fault reason config_failed node 1" in x for x in lines),
              f"QEMU image: no drive answers: configuration failed on node 1 ({[x for x in lines if 'state' in x][-1:]})")
    finally:
        b.close()


if not shutil.which("qemu-system-arm"):
    sys.exit("FAIL: no qemu-system-arm (make deps installs it)")
for elf in ("kinsync-stm32f405.elf", "kinsync-stm32f405-qemu.elf"):
    if not os.path.isfile(os.path.join(BUILD, "fw", elf)):
        sys.exit(f"FAIL: no {BUILD}/fw/{elf} (make firmware)")
bxcan_image()
slcan_image()
print(f"test_images: {len(failures)} failed")
sys.exit(1 if failures else 0)
