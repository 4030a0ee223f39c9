#!/usr/bin/python3
"""The C codecs agree with firmware/bus/kinsync.dbc, byte for byte, both ways, for every message.

cantools reads the DBC; the C side is tests/bus/codec_cli (built by `make test` in the san
variant: ${BUILD:-build}/san/tests/bus/codec_cli), which runs firmware/bus/ks_cia.c and
firmware/link. The two sides share only the DBC's message and signal names. For each message:

- vectors of physical values per signal (range ends, zero, negatives, typical values, scaled
  rounding cases just below / above half an LSB and exact ties, float32 edge values) encoded by
  cantools equal the C encoder's bytes; the same bytes from C decode with cantools to the input
  (within half an LSB) and the C decoder gives cantools' values (to float32 rounding);
- random payloads decode the same with both;
- host-link encoders refuse (-1) what the frame cannot carry: non-finite floats, scaled values
  whose rounded raw value leaves the signal's range, enumerations above the DBC maximum;
- decoders refuse another DLC and ids of other messages;
- every CAN id constant of firmware/bus/ks_can.h matches the DBC, and the C value-name tables
  match the DBC's VAL_ tables.

Scaled values: C rounds the exact float value to nearest, ties away from zero. cantools divides
in double and rounds ties to even, so on an exact tie (the physical value exactly between two raw
values: both are nearest) the test requires C's rule and accepts either neighbour from cantools.

Takes no arguments; runs from the repo root; KS_TEST_SEED changes the random vectors.
Needs the venv of `make deps` (KS_VENV, or ~/.cache/kinsync/venv), where cantools lives.
"""
import os
import sys

VENV = os.environ.get("KS_VENV") or os.path.join(os.path.expanduser("~"), ".cache", "kinsync", "venv")
if os.path.realpath(sys.prefix) != os.path.realpath(VENV) and not os.environ.get("KS_DBC_TEST_IN_VENV"):
    _py = os.path.join(VENV, "bin", "python")
    if not os.access(_py, os.X_OK):
        sys.exit(f"test_dbc_codecs: no Python venv at {VENV} (cantools is installed there): run make deps")
    os.environ["KS_DBC_TEST_IN_VENV"] = "1"
    os.execv(_py, [_py, os.path.abspath(__file__)] + sys.argv[1:])

import math  # noqa: E402
import random  # noqa: E402
import re  # noqa: E402
import struct  # noqa: E402
import subprocess  # noqa: E402
from fractions import Fraction  # noqa: E402

try:
    import cantools  # noqa: E402
except ImportError:
    sys.exit(f"test_dbc_codecs: cantools is missing from the venv {VENV}: run make deps")

DBC = "firmware/bus/kinsync.dbc"
HEADER = "firmware/bus/ks_can.h"
CLI = os.path.join(os.environ.get("BUILD", "build"), "san/tests/bus/codec_cli")
SEED = int(os.environ.get("KS_TEST_SEED", "20261212"))
RANDOM_VECTORS = 8      # random vectors per message, besides the edge-value ones
RANDOM_PAYLOADS = 12    # random payloads per message, decoded by both sides
LINK_PREFIXES = ("LINK_", "FW_")  # host-link messages: their encoders refuse bad values
C_OFFSET = {"GainExcess": 1}      # the C struct holds the signal + this (FW_EE: gain = GainExcess + 1)
# ks_can.h function-code bases of the node messages NAME_<node>
NODE_BASES = {"KS_ID_EMCY": "EMCY", "KS_ID_TPDO1": "TPDO1", "KS_ID_RPDO1": "RPDO1",
              "KS_ID_SDO_TX": "SDO_TX", "KS_ID_SDO_RX": "SDO_RX", "KS_ID_HEARTBEAT": "HEARTBEAT"}
# value tables of the C name functions (and ks_cia's NMT enum) against the DBC's VAL_ tables
NAME_TABLES = ["LINK_COMMAND.Command", "LINK_COMMAND.Param", "FW_STATUS.State", "FW_STATUS.Reason",
               "FW_FAULT.Reason", "NMT.NMT_Command"]

failures = []
stats = {"messages": 0, "vectors": 0, "ties": 0, "ties_cantools_other_way": 0, "refusals": 0,
         "payloads": 0, "rejects": 0}


def fail(what):
    failures.append(what)
    if len(failures) <= 40:
        print("FAIL:", what)


# ---- float32 helpers ----
def f32(x):
    """x rounded to float32 (inf when it overflows, like a C cast)."""
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def f32_bits(x):
    return struct.unpack("<I", struct.pack("<f", x))[0]


def f32_from_bits(b):
    return struct.unpack("<f", struct.pack("<I", b & 0xFFFFFFFF))[0]


def f32_step(x, up):
    """The next float32 above (up) or below x."""
    if x == 0:
        return f32_from_bits(1) if up else -f32_from_bits(1)
    b = f32_bits(x)
    return f32_from_bits(b + 1 if (x > 0) == up else b - 1)


def ulp32(x):
    """Unit in the last place of float32 at |x| (a Fraction)."""
    x = abs(float(x))
    if x < 2.0 ** -126:
        return Fraction(2) ** -149
    e = math.frexp(x)[1] - 1
    return Fraction(2) ** (e - 23)


def round_half_away(q):
    n = math.floor(abs(q) + Fraction(1, 2))
    return n if q >= 0 else -n


def fmt(v):
    if isinstance(v, int):
        return str(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return v.hex()


def parse_num(s):
    if re.fullmatch(r"-?\d+", s):
        return int(s)
    try:
        return float.fromhex(s)
    except ValueError:
        return float(s)


# ---- the DBC's signals as the C side sees them ----
class Sig:
    def __init__(self, s):
        self.s = s
        self.name = s.name
        self.is_float = s.is_float
        self.scale = Fraction(repr(s.scale))
        self.offset = Fraction(repr(s.offset))
        self.scaled = not self.is_float and (self.scale != 1 or self.offset != 0)
        self.c_offset = C_OFFSET.get(s.name, 0)
        if s.is_signed:
            blo, bhi = -(1 << (s.length - 1)), (1 << (s.length - 1)) - 1
        else:
            blo, bhi = 0, (1 << s.length) - 1
        self.bit_lo, self.bit_hi = blo, bhi
        self.lo = self._bound(s.minimum, blo, True)
        self.hi = self._bound(s.maximum, bhi, False)

    def _bound(self, v, braw, is_lo):
        """Raw bound: the bit range, narrowed by the DBC's [min|max] unless that is the bit range
        written to 6 significant digits (as DBC tools do)."""
        if v is None or self.is_float:
            return braw
        bphys = braw * self.scale + self.offset
        if float("%.6g" % float(bphys)) == v:
            return braw
        q = (Fraction(repr(v)) - self.offset) / self.scale
        return max(braw, math.ceil(q)) if is_lo else min(braw, math.floor(q))

    def snap(self, x):
        """x as the C struct can hold it: float32 (of x + c_offset) for float and scaled signals."""
        if not (self.is_float or self.scaled):
            return int(x)
        held = f32(float(x) + self.c_offset)
        return held - self.c_offset if math.isfinite(held) else held

    def exact_raw(self, x):
        """The raw value C must send for x (ties away from zero), as a (raw, is_tie) pair."""
        q = (Fraction(x) - self.offset) / self.scale
        return round_half_away(q), (q - math.floor(q)) == Fraction(1, 2)

    def valid(self, x):
        if self.is_float:
            return math.isfinite(x)
        if not self.scaled:
            return self.lo <= x <= self.hi
        if not math.isfinite(x):
            return False
        return self.lo <= self.exact_raw(x)[0] <= self.hi

    def held_step(self, x, up):
        return f32_step(x + self.c_offset, up) - self.c_offset

    def candidates(self, rng):
        """Valid values (edge, typical, rounding cases) and values the C encoder must refuse."""
        if self.is_float:
            vals = [0.0, -0.0, 1.0, -1.0, 0.5, -2.25, f32(0.1), f32(-1234.5678), f32(math.pi),
                    f32_from_bits(0x7F7FFFFF), -f32_from_bits(0x7F7FFFFF), f32_from_bits(1),
                    f32_from_bits(0x00800000), f32(1e-7), f32(6.02e23)]
            while len(vals) < 20:
                v = f32_from_bits(rng.getrandbits(32))
                if math.isfinite(v):
                    vals.append(v)
            return vals, [math.nan, math.inf, -math.inf]
        lo, hi = self.lo, self.hi
        raws = {lo, hi, lo + 1, hi - 1, (lo + hi) // 2}
        raws |= {r for r in (0, 1, -1, 2) if lo <= r <= hi}
        for band in (100, 10 ** 4, 10 ** 6, None):
            a, b = (lo, hi) if band is None else (max(lo, -band), min(hi, band))
            if a <= b:
                raws |= {rng.randint(a, b) for _ in range(2)}
        if not self.scaled:
            vals = sorted(raws)
            bad = [hi + 1, self.bit_hi] if hi < self.bit_hi else []
            return vals, sorted(set(bad))
        phys = [r * self.scale + self.offset for r in sorted(raws)]
        # rounding cases: just below / above half an LSB around a few raw values
        for r in [0, 1, -1, rng.randint(lo, hi), rng.randint(max(lo, -1000), min(hi, 1000))]:
            for d in (Fraction(49, 100), Fraction(51, 100), Fraction(-49, 100), Fraction(-51, 100)):
                phys.append((r + d) * self.scale + self.offset)
        # exact ties, representable in float32: scale = 1/N, N = 2^p q (q odd): x = m / 2^(p+1), m odd
        n = (1 / self.scale).numerator
        p = (n & -n).bit_length() - 1
        for m in (1, 3, 5, -1, -3, 1001, -777, 2 ** 13 + 1):
            phys.append(Fraction(m, 2 ** (p + 1)) + self.offset)
        vals, bad = [], [math.nan, math.inf, -math.inf]
        for x in phys:
            x = self.snap(float(x))
            (vals if self.valid(x) else bad).append(x)
        # the largest / smallest value C can hold that still fits, and the first ones that do not
        for end, up in ((hi, True), (lo, False)):
            x = self.snap(float(end * self.scale + self.offset))
            while math.isfinite(x) and not self.valid(x):
                x = self.held_step(x, not up)
            vals.append(x)
            y = x
            while self.valid(y):
                y = self.held_step(y, up)
            bad.append(y)
        bad.append(self.snap(float((hi + 2) * self.scale * 2 + self.offset)))
        bad = [b for b in bad if not self.valid(b)]
        return vals, bad


def family(msg):
    """Messages one C decoder handles: NAME_<node> of one function code, or the 4 pose parts."""
    if msg.name.startswith("LINK_POSE_"):
        return "LINK_POSE"
    return re.sub(r"_\d+$", "", msg.name)


# ---- talking to the C side ----
class Cli:
    def __init__(self, path):
        self.path = path
        self.lines = []

    def ask(self, line):
        self.lines.append(line)
        return len(self.lines) - 1

    def run(self):
        r = subprocess.run([self.path], input="\n".join(self.lines) + "\n", capture_output=True, text=True)
        answers = r.stdout.splitlines()
        if r.returncode != 0 or len(answers) != len(self.lines):
            sys.exit(f"test_dbc_codecs: {self.path} failed (exit {r.returncode}, {len(answers)} answers to "
                     f"{len(self.lines)} requests):\n{r.stderr[-3000:]}")
        return answers


def parse_dec(answer):
    """'ok NAME k=v ...' -> (NAME, {k: number}), or (None, answer)."""
    w = answer.split()
    if not w or w[0] != "ok":
        return None, answer
    return w[1], {k: parse_num(v) for k, v in (x.split("=", 1) for x in w[2:])}


def check_c_decoded(where, sig, c, raw):
    """The C decoder's value c of raw (from cantools) is right: ints equal, float32 bits equal,
    scaled values correctly rounded to float32 (1 ulp of what C holds when that is rounded twice)."""
    if not (sig.is_float or sig.scaled):
        if c != raw:
            fail(f"{where}: C decoded {sig.name}={c}, cantools {raw}")
    elif sig.is_float:
        py = f32_from_bits(f32_bits(raw)) if isinstance(raw, float) else raw
        if not (math.isnan(c) and math.isnan(py)) and f32_bits(c) != f32_bits(py):
            fail(f"{where}: C decoded {sig.name}={c!r}, cantools {py!r}")
    else:
        t = raw * sig.scale + sig.offset
        held = t + sig.c_offset
        tol = ulp32(held) / 2 if (abs(raw) <= 2 ** 24 and sig.c_offset == 0) else ulp32(held)
        if not math.isfinite(c) or abs(Fraction(c) - t) > tol:
            fail(f"{where}: C decoded {sig.name}={c!r}, exact {float(t)!r} (raw {raw}), off by more than {float(tol)}")


def check_messages(db, rng):
    cli = Cli(CLI)
    jobs = []  # (kind, message, data..., answer index)
    for msg in db.messages:
        stats["messages"] += 1
        sigs = [Sig(s) for s in msg.signals]
        is_link = msg.name.startswith(LINK_PREFIXES)
        cands = {}
        for s in sigs:
            good, bad = s.candidates(rng)
            cands[s.name] = (good, bad)
        n_edge = max([len(g) for g, _ in cands.values()] + [1])
        vectors = []
        for i in range(n_edge + RANDOM_VECTORS):
            v = {}
            for k, s in enumerate(sigs):
                good = cands[s.name][0]
                v[s.name] = good[(i + 3 * k) % len(good)] if i < n_edge else rng.choice(good)
            vectors.append(v)
        for v in vectors:
            req = "enc " + msg.name + "".join(f" {k}={fmt(x)}" for k, x in v.items())
            jobs.append(("enc", msg, sigs, v, cli.ask(req)))
        if is_link:
            base = vectors[0]
            for s in sigs:
                for b in cands[s.name][1]:
                    v = dict(base, **{s.name: b})
                    req = "enc " + msg.name + "".join(f" {k}={fmt(x)}" for k, x in v.items())
                    jobs.append(("refuse", msg, s, v, cli.ask(req)))
        for _ in range(RANDOM_PAYLOADS if msg.length else 1):
            data = bytes(rng.getrandbits(8) for _ in range(msg.length))
            jobs.append(("payload", msg, sigs, data, cli.ask(f"dec 0x{msg.frame_id:X} {data.hex() or '-'}")))
        if msg.name != "SYNC":  # no C decoder (no payload): only its encoder is checked
            data = bytes(rng.getrandbits(8) for _ in range(8))
            bad = [("dlc", msg.frame_id, data[:msg.length - 1]), ("dlc", msg.frame_id, data[:msg.length + 1])]
            others = [m.frame_id for m in db.messages if family(m) != family(msg)]
            for fid in rng.sample(others, 6) + [msg.frame_id ^ 0x400]:
                bad.append(("id", fid, data[:msg.length]))
            for why, fid, payload in bad:
                if why == "dlc" and len(payload) == msg.length:
                    continue
                jobs.append(("reject", msg, why, (fid, payload),
                             cli.ask(f"decas {msg.name} 0x{fid:X} {payload.hex() or '-'}")))
    answers = cli.run()

    # the C decodes of cantools' bytes go in a second round
    cli2 = Cli(CLI)
    second = []
    for kind, msg, a, b, idx in jobs:
        ans = answers[idx]
        if kind == "enc":
            py_bytes = check_enc(msg, a, b, ans)
            if py_bytes is not None:
                second.append((msg, a, py_bytes, cli2.ask(f"dec 0x{msg.frame_id:X} {py_bytes.hex() or '-'}")))
        elif kind == "refuse":
            stats["refusals"] += 1
            if ans != "err refused":
                fail(f"{msg.name}: C encoder accepted {a.name}={b!r} (must refuse): {ans}")
        elif kind == "payload":
            stats["payloads"] += 1
            check_dec(msg, a, b, ans, "random payload")
        elif kind == "reject":
            stats["rejects"] += 1
            if ans != "err rejected":
                fail(f"{msg.name}: C decoder accepted a frame with wrong {a} (id 0x{b[0]:X}, {b[1].hex()}): {ans}")
    answers2 = cli2.run()
    for msg, sigs, py_bytes, idx in second:
        check_dec(msg, sigs, py_bytes, answers2[idx], "cantools-encoded")


def check_enc(msg, sigs, v, ans):
    """C's bytes for vector v equal cantools'; cantools decodes them back to v. Returns cantools' bytes."""
    stats["vectors"] += 1
    where = f"{msg.name} {v}"
    w = ans.split()
    if len(w) != 4 or w[0] != "ok":
        fail(f"{where}: C encoder: {ans}")
        return None
    fid, dlc = int(w[1], 16), int(w[2])
    c_bytes = b"" if w[3] == "-" else bytes.fromhex(w[3])
    if fid != msg.frame_id or dlc != msg.length or len(c_bytes) != dlc:
        fail(f"{where}: C frame id 0x{fid:X} DLC {dlc}, DBC 0x{msg.frame_id:X} DLC {msg.length}")
        return None
    py_bytes = msg.encode(v, scaling=True, padding=False, strict=False)
    ties = {}
    for s in sigs:
        if s.scaled:
            raw, tie = s.exact_raw(v[s.name])
            if tie:
                ties[s.name] = raw
    if not ties:
        if c_bytes != py_bytes:
            fail(f"{where}: C bytes {c_bytes.hex()} != cantools {py_bytes.hex()}")
    else:
        # exact ties: C's raw must be the tie rounded away from zero, cantools' one of the two neighbours
        stats["ties"] += len(ties)
        py_raw = msg.decode(py_bytes, decode_choices=False, scaling=False)
        want = dict(py_raw)
        for name, raw in ties.items():
            s = next(x for x in sigs if x.name == name)
            q = (Fraction(v[name]) - s.offset) / s.scale
            if abs(py_raw[name] - q) != Fraction(1, 2):
                fail(f"{where}: cantools raw {name}={py_raw[name]} is not a neighbour of the tie {q}")
            if py_raw[name] != raw:
                stats["ties_cantools_other_way"] += 1
            want[name] = raw
        want_bytes = msg.encode(want, scaling=False, padding=False, strict=False)
        if c_bytes != want_bytes:
            fail(f"{where}: C bytes {c_bytes.hex()} != {want_bytes.hex()} (ties {ties} away from zero)")
    # cantools reads C's bytes back to the input, within half an LSB
    back = msg.decode(c_bytes, decode_choices=False, scaling=True)
    back_raw = msg.decode(c_bytes, decode_choices=False, scaling=False)
    for s in sigs:
        x, y = v[s.name], back[s.name]
        if s.is_float:
            ok = f32_bits(y) == f32_bits(x)
        elif s.scaled:
            exact = Fraction(back_raw[s.name]) * s.scale + s.offset
            ok = abs(exact - Fraction(x)) <= s.scale / 2 and abs(y - x) <= float(s.scale) / 2 + 1e-12 * max(1.0, abs(x))
        else:
            ok = y == x
        if not ok:
            fail(f"{where}: cantools decodes C's {s.name} as {y!r}, sent {x!r}")
    return py_bytes


def check_dec(msg, sigs, data, ans, what):
    """The C decoder reads data like cantools does."""
    where = f"{msg.name} {what} {data.hex()}"
    name, vals = parse_dec(ans)
    if name is None:
        fail(f"{where}: C decoder: {ans}")
        return
    if name != msg.name:
        fail(f"{where}: C decoded as {name}")
        return
    if set(vals) != {s.name for s in sigs}:
        fail(f"{where}: C signals {sorted(vals)} != DBC {sorted(s.name for s in sigs)}")
        return
    raw = msg.decode(data, decode_choices=False, scaling=False)
    for s in sigs:
        check_c_decoded(where, s, vals[s.name], raw[s.name])


def check_ids(db):
    text = open(HEADER).read()
    header = {k: int(v, 16) for k, v in re.findall(r"#define\s+(KS_ID_\w+)\s+(0x[0-9A-Fa-f]+)u?\b", text)}
    header["KS_BUS_MAX_NODE"] = int(re.search(r"#define\s+KS_BUS_MAX_NODE\s+(\d+)", text).group(1))
    cli = Cli(CLI)
    cli.ask("ids")
    w = cli.run()[0].split()
    if not w or w[0] != "ok":
        fail(f"codec_cli ids: {' '.join(w)}")
        return
    compiled = {k: int(v, 0) for k, v in (x.split("=", 1) for x in w[1:])}
    if compiled != header:
        fail(f"ks_can.h constants {header} != the ones compiled into codec_cli {compiled}")
    by_name = {m.name: m for m in db.messages}
    covered = set()
    max_node = header["KS_BUS_MAX_NODE"]
    for const, value in header.items():
        if const == "KS_BUS_MAX_NODE":
            continue
        if const in NODE_BASES:
            fam = NODE_BASES[const]
            nodes = sorted(int(m.group(1)) for m in (re.fullmatch(fam + r"_(\d+)", n) for n in by_name) if m)
            if nodes != list(range(1, max_node + 1)):
                fail(f"{const}: DBC has {fam}_n for n in {nodes}, not 1..{max_node} (KS_BUS_MAX_NODE)")
            for n in nodes:
                m = by_name[f"{fam}_{n}"]
                covered.add(m.name)
                if m.frame_id != value + n:
                    fail(f"{const} + {n} = 0x{value + n:X}, DBC {m.name} is 0x{m.frame_id:X}")
        else:
            mname = const[len("KS_ID_"):]
            if mname not in by_name:
                fail(f"{const}: no message {mname} in the DBC")
                continue
            covered.add(mname)
            if by_name[mname].frame_id != value:
                fail(f"{const} = 0x{value:X}, DBC {mname} is 0x{by_name[mname].frame_id:X}")
    for m in db.messages:
        if m.name not in covered:
            fail(f"DBC message {m.name} (0x{m.frame_id:X}) has no id constant in {HEADER}")
    print(f"ids: {len(header) - 1} constants of {HEADER} match the DBC ({len(covered)} messages)")


def check_names(db):
    cli = Cli(CLI)
    for t in NAME_TABLES:
        cli.ask(f"names {t}")
    for t, ans in zip(NAME_TABLES, cli.run()):
        mname, sname = t.split(".")
        sig = db.get_message_by_name(mname).get_signal_by_name(sname)
        want = {int(k): str(v) for k, v in sig.choices.items()}
        w = ans.split()
        if not w or w[0] != "ok":
            fail(f"names {t}: {ans}")
            continue
        got = {int(k): v for k, v in (x.split("=", 1) for x in w[1:])}
        if got != want:
            fail(f"names {t}: C {got} != DBC VAL_ {want}")
    print(f"names: {len(NAME_TABLES)} value tables match the DBC's VAL_")


def main():
    if not os.path.exists(DBC):
        sys.exit(f"test_dbc_codecs: {DBC} not found: run from the repo root")
    if not os.access(CLI, os.X_OK):
        sys.exit(f"test_dbc_codecs: {CLI} not built: make {CLI} (or make test)")
    db = cantools.database.load_file(DBC)
    rng = random.Random(SEED)
    check_ids(db)
    check_names(db)
    check_messages(db, rng)
    print(f"codecs (seed {SEED}): {stats['messages']} messages, {stats['vectors']} vectors both ways, "
          f"{stats['ties']} exact ties ({stats['ties_cantools_other_way']} rounded the other way by cantools), "
          f"{stats['refusals']} refusals, {stats['payloads']} random payloads, {stats['rejects']} wrong id/DLC")
    if failures:
        print(f"test_dbc_codecs: {len(failures)} failures")
        return 1
    print("test_dbc_codecs: C codecs agree with the DBC")
    return 0


if __name__ == "__main__":
    sys.exit(main())
