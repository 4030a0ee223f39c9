"""The MCU image on the rig's host: tools/hil/run --image ELF runs it in qemu-system-arm
(netduinoplus2, an STM32F405) for the whole guest, and hands the guest two serial ports:

    /dev/hvc0   the image's USART1 (SLCAN: the scenarios' slcand makes it slcan0), a virtio
                console: whole buffers per transfer, where a 16550 costs the TCG guest an emulated
                port access per byte (docs/rig.md)
    /dev/ttyS1  that QEMU's monitor (a scenario writes "system_reset" to reset the board)

Everything the image sends on USART1 is also logged to OUT/image/usart1.log, which the guest reads
through the shared OUT folder. See docs/rig.md, "The MCU image in the rig".
"""

import atexit
import hashlib
import os
import shutil
import subprocess
import tempfile
import time

GUEST_TTY = "/dev/hvc0"        # the guest's only virtio console
GUEST_MONITOR = "/dev/ttyS1"   # the guest's first serial port after vng's console (ttyS0)


class ImageError(Exception):
    pass


class McuImage:
    def __init__(self, elf, out):
        if not os.path.isfile(elf):
            raise ImageError(f"no image {elf} (make firmware builds it)")
        if not shutil.which("qemu-system-arm"):
            raise ImageError("no qemu-system-arm (make deps installs it)")
        self.elf = os.path.abspath(elf)
        self.dir = os.path.join(out, "image")
        self.log = os.path.join(self.dir, "usart1.log")
        # unix socket paths are limited to 108 bytes: a short private folder, not OUT
        self.sockets = tempfile.mkdtemp(prefix="kinsync-image-")
        self.usart1 = os.path.join(self.sockets, "usart1")
        self.monitor = os.path.join(self.sockets, "monitor")
        self.proc = None
        self.summary = None

    def start(self):
        """Starts QEMU; returns (guest QEMU options, guest environment)."""
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)
        # real-time, above the guest's QEMU: a starved emulator delivers its timers late and the
        # image's clock falls behind (measured: 82 % of real time under the rig's load)
        cmd = ["chrt", "-f", "20", "qemu-system-arm", "-M", "netduinoplus2", "-display", "none", "-kernel", self.elf,
               "-chardev", f"socket,id=usart1,path={self.usart1},server=on,wait=off,logfile={self.log}",
               "-serial", "chardev:usart1",
               "-monitor", f"unix:{self.monitor},server=on,wait=off"]
        self.qemu_log = open(os.path.join(self.dir, "qemu.log"), "w")
        self.qemu_log.write(" ".join(cmd) + "\n")
        self.qemu_log.flush()
        self.proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=self.qemu_log,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        atexit.register(self.stop)  # whatever ends the run ends this QEMU too
        for _ in range(100):
            if self.proc.poll() is not None:
                raise ImageError(f"qemu-system-arm exited ({self.proc.returncode}) before its sockets "
                                 f"were up: see {self.dir}/qemu.log")
            if os.path.exists(self.usart1) and os.path.exists(self.monitor):
                break
            time.sleep(0.1)
        else:
            raise ImageError(f"qemu-system-arm made no sockets in 10 s: see {self.dir}/qemu.log")
        opts = (f"-device virtio-serial-pci,id=imageser -chardev socket,id=image,path={self.usart1} "
                f"-device virtconsole,bus=imageser.0,chardev=image "
                f"-chardev socket,id=imagemon,path={self.monitor} -device isa-serial,chardev=imagemon")
        env = {"HIL_IMAGE_TTY": GUEST_TTY, "HIL_IMAGE_MONITOR": GUEST_MONITOR, "HIL_IMAGE_LOG": self.log}
        return opts, env

    def stop(self):
        """Stops QEMU (once); returns the run summary's "image" entry."""
        if self.summary is not None:
            return self.summary
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.sockets, ignore_errors=True)
        lines = []
        if os.path.exists(self.log):
            with open(self.log, "rb") as f:
                text = f.read().replace(b"\r", b"\n").decode("ascii", "replace")
            lines = [l for l in text.split("\n") if l.startswith("kinsync-stm32f405:")]
        with open(self.elf, "rb") as f:
            sha = hashlib.sha256(f.read()).hexdigest()
        version = subprocess.run(["qemu-system-arm", "--version"], capture_output=True, text=True).stdout
        boots = [l for l in lines if ": boot (" in l]
        self.summary = {"elf": self.elf, "sha256": sha, "machine": "netduinoplus2",
                        "qemu": version.splitlines()[0] if version else None,
                        "boots": len(boots), "first_boot": boots[0] if boots else None, "log": self.log}
        return self.summary
