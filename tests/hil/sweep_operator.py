"""The fault sweep's operator on LCM (tests/hil/fault_sweep.sh): sends the COMMANDs and the bad poses of
the sweep.

usage: sweep_operator.py --actions FIFO [--build BUILD]
Actions, one per line on FIFO (a named pipe, held open so writers may come and go):
  command start|stop|hold|fault_reset   a ks_command_t on COMMAND
  pose jump PID                         the pose source's next OBJECT_POSES again, frame 0 moved JUMP_M
                                        along x and stamped now: a jump no object makes; the source (PID)
                                        is stopped (SIGSTOP) while it goes out, so no pose of its own can
                                        be newer and make the gateway refuse this one (lcm_stamp)
  pose not_finite                       the source's next OBJECT_POSES with frame 0's x NaN
  quit
It listens to OBJECT_POSES only while it waits for the pose a bad one copies: idle, it costs the busy
guest nothing. Every action goes to stdout with its CLOCK_REALTIME instant (the clock of candump's and
the LCM log's timestamps). Runs on the venv's Python (the PyPI lcm module), BUILD/lcmtypes/python on the
path.
"""
import argparse
import math
import os
import select
import signal
import sys
import time

import lcm

SOURCE = "fault_sweep"
JUMP_M = 0.5  # too fast for the firmware (1 m/s) while the pose it follows is less than 0.5 s older: at 0.1 m a
# busy guest once took over 100 ms from the source's last pose to the jump, and 0.1 m in 0.1 s is not a jump
POSE_WAIT_S = 1.0  # the pose source publishes at 30 Hz
COMMANDS = {"start": 1, "stop": 2, "hold": 3, "fault_reset": 4}


def now_us():
    return time.monotonic_ns() // 1000


def say(what):
    print(f"{time.time():.6f} {what}", flush=True)


class Operator:
    def __init__(self, kinsync, lc):
        self.k, self.lc = kinsync, lc
        self.seq = {"COMMAND": 0, "OBJECT_POSES": 0}

    def publish(self, channel, msg):
        msg.utime = now_us()
        msg.seq = self.seq[channel]
        self.seq[channel] += 1
        self.lc.publish(channel, msg.encode())

    def command(self, name):
        if name not in COMMANDS:
            return f"unknown command '{name}' ({', '.join(COMMANDS)})"
        c = self.k.ks_command_t()
        c.command = COMMANDS[name]
        self.publish("COMMAND", c)
        return None

    def source_pose(self):
        """The pose source's next OBJECT_POSES with a frame (None after POSE_WAIT_S)."""
        got = []

        def keep(_channel, data):
            m = self.k.ks_object_poses_t.decode(data)
            if m.source != SOURCE and m.n_frames > 0:
                got.append(m)

        sub = self.lc.subscribe("OBJECT_POSES", keep)
        end = time.monotonic() + POSE_WAIT_S
        while not got and time.monotonic() < end:
            self.lc.handle_timeout(max(1, int((end - time.monotonic()) * 1000)))
        self.lc.unsubscribe(sub)
        return got[0] if got else None

    def bad_pose(self, kind, source_pid=None):
        m = self.source_pose()
        if m is None:
            return f"no OBJECT_POSES of the pose source in {POSE_WAIT_S} s"
        m.source = SOURCE
        f = m.frames[0]
        f.position = [f.position[0] + JUMP_M if kind == "jump" else math.nan, f.position[1], f.position[2]]
        if source_pid is not None:
            os.kill(source_pid, signal.SIGSTOP)
        try:
            f.stamp_us = now_us()  # newer than any pose of the (stopped) source
            self.publish("OBJECT_POSES", m)
        finally:
            if source_pid is not None:
                os.kill(source_pid, signal.SIGCONT)
        return None

    def act(self, line):
        w = line.split()
        if len(w) == 2 and w[0] == "command":
            err = self.command(w[1])
        elif w == ["pose", "not_finite"]:
            err = self.bad_pose("not_finite")
        elif len(w) == 3 and w[:2] == ["pose", "jump"] and w[2].isdigit():
            err = self.bad_pose("jump", int(w[2]))
        else:
            err = f"not an action: '{line}' (command NAME, pose jump PID, pose not_finite, quit)"
        say(f"{line}: " + (f"refused: {err}" if err else "sent"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--actions", required=True)
    ap.add_argument("--build", default="build")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "lcmtypes", "python"))
    import kinsync

    op = Operator(kinsync, lcm.LCM())
    fifo = os.open(a.actions, os.O_RDWR | os.O_NONBLOCK)  # read-write: never an EOF between writers
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    say("ready")
    pending = b""
    while True:
        select.select([fifo], [], [])
        pending += os.read(fifo, 4096)
        *lines, pending = pending.split(b"\n")
        for raw in lines:
            line = raw.decode("ascii", "replace").strip()
            if line == "quit":
                say("quit")
                return
            if line:
                op.act(line)


if __name__ == "__main__":
    main()
