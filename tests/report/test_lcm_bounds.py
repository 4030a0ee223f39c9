#!/usr/bin/python3
"""tools/report/lcm_bounds.py, the bounds check before the generated Python decoders: the layout's
fingerprints equal the generated classes'; sample messages of every type pass, every prefix and a longer
buffer do not; each bad length or count is refused with the field, the byte and the words of the C++
check (tests/gateway/test_lcm_bounds.cpp); whatever passes among damaged messages decodes, and encodes to
a message that passes again. BUILD (default build) holds the generated Python types and layout."""
import os
import random
import struct
import sys

BUILD = os.environ.get("BUILD", "build")
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [os.path.join(BUILD, "lcmtypes", "python"), os.path.join(HERE, "..", "..", "tools", "report")]
import kinsync  # noqa: E402
from ks_lcm_schema import SCHEMA  # noqa: E402
from lcm_bounds import check  # noqa: E402

fails = []


def expect(ok, what):
    print(("ok  " if ok else "FAIL") + " " + what)
    if not ok:
        fails.append(what)


def text(r, n):
    return "".join(r.choice("abcdefgh") for _ in range(r.randrange(n + 1)))


def samples(r):
    """One message of every type with lengths and counts drawn from r."""
    p = kinsync.ks_object_poses_t()
    p.source, p.n_frames = text(r, 12), r.randrange(4)
    for i in range(p.n_frames):
        f = kinsync.ks_object_frame_t()
        f.id, f.position, f.orientation = i, [r.random()] * 3, [r.random()] * 4
        p.frames.append(f)
    j = kinsync.ks_joint_state_t()
    j.n_joints = n = r.randrange(16)
    j.position = j.velocity = j.command = [r.random()] * n
    j.statusword, j.drive_state = [r.randrange(65536)] * n, [text(r, 20) for _ in range(n)]
    e = kinsync.ks_ee_state_t()
    e.n_ees = n = r.randrange(4)
    e.position = e.rotvec = e.target_position = e.target_rotvec = [[r.random()] * 3] * n
    e.pos_error = e.rot_error = [r.random()] * n
    e.velocity = e.target_velocity = [[r.random()] * 6] * n
    s = kinsync.ks_planner_status_t()
    s.state_name, s.reason_name, s.n_ees = text(r, 10), text(r, 10), n
    s.err_norm = s.gain = [0.5] * n
    s.winner = [True] * n
    f = kinsync.ks_fault_t()
    f.source, f.reason_name, f.text = text(r, 8), text(r, 8), text(r, 60)
    return [p, j, e, s, f, kinsync.ks_command_t()]


def name(m):
    return type(m).__name__


r = random.Random(3)
for n, layout in SCHEMA.items():
    got = struct.unpack(">Q", getattr(kinsync, n)._get_packed_fingerprint())[0]
    expect(layout["fingerprint"] == got, f"{n}: layout fingerprint 0x{layout['fingerprint']:016x} = the generated 0x{got:016x}")

cut_ok = True
for _ in range(50):
    for m in samples(r):
        b = m.encode()
        cut_ok &= check(SCHEMA, name(m), b) is None and all(check(SCHEMA, name(m), b[:k]) for k in range(len(b)))
        cut_ok &= check(SCHEMA, name(m), b + b"\0") == f"1 byte after the end of the {name(m)} (byte {len(b)})"
expect(cut_ok, "300 sample messages pass; every prefix of them and one byte more do not")

hostile = bytes.fromhex("5bc2be39fb6c50b3" "0000000000000000" "00000000" "80000000")
why = check(SCHEMA, "ks_object_poses_t", hostile)
expect(why == "source (byte 20): string length -2147483648, 0 bytes left (a length counts the NUL: 1 or more)",
       f"issue 11's 24 bytes: {why}")
p = kinsync.ks_object_poses_t()
p.source = "ab"
good = bytearray(p.encode())  # source length at 20..23, "ab\0" at 24..26, n_frames at 27..28
for at, value, want in ((27, b"\xff\xff", "frames (byte 29): count n_frames = -1 is negative"),
                        (27, b"\x7f\xff", "frames (byte 29): n_frames = 32767: 32767 values need at least 72 bytes each, 0 left"),
                        (26, b"c", "source (byte 20): the string of 3 bytes does not end in a NUL"),
                        (25, b"\0", "source (byte 20): a NUL inside the string, at its byte 1"),
                        (20, b"\0\0\0\0", "source (byte 20): string length 0, 5 bytes left (a length counts the NUL: 1 or more)")):
    b = bytearray(good)
    b[at:at + len(value)] = value
    why = check(SCHEMA, "ks_object_poses_t", bytes(b))
    expect(why == want, f"refused: {why}")
why = check(SCHEMA, "ks_object_poses_t", kinsync.ks_command_t().encode())
expect(why.endswith("(the bytes are a ks_command_t)"), f"another type named: {why}")

passed = refused = 0
same = True
for _ in range(3000):
    m = r.choice(samples(r)[:5])  # a COMMAND has no length or count to damage
    b = bytearray(m.encode())
    at = r.randrange(8, len(b))
    if r.random() < 0.5:
        b[at] ^= r.randrange(1, 256)
    else:
        at = min(at, len(b) - 4)
        b[at:at + 4] = struct.pack(">i", r.choice([-2**31, -1, 0, 1, 2, 0x7fff, 0x8000, 2**31 - 1]))
    if check(SCHEMA, name(m), bytes(b)) is None:
        passed += 1  # decodes; values may change on the way (a byte that is no UTF-8, a boolean 7), not bounds
        same &= check(SCHEMA, name(m), type(m).decode(bytes(b)).encode()) is None
    else:
        refused += 1
expect(passed > 100 and refused > 100 and same,
       f"3000 damaged messages: {passed} passed, decode, and encode again to a message that passes ({same}), "
       f"{refused} refused")
print(f"test_lcm_bounds: {len(fails)} failed")
sys.exit(1 if fails else 0)
