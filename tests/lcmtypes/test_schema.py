#!/usr/bin/python3
"""lcmtypes/lcm_schema.py, the layout generator of the bounds checks: on the project's .lcm files it
must agree with lcm-gen (the fingerprints, also tested against the generated C++ and Python); here, what
it refuses: each bad definition stops it with exit 2 and FILE:LINE: what, and writes nothing."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCHEMA = os.path.join(HERE, "..", "..", "lcmtypes", "lcm_schema.py")
fails = []

BAD = {  # .lcm text -> what the message must say
    "struct a_t { int32_t n; double x[m]; }": "a_t.x: array size 'm' is not an earlier integer field of a_t",
    "struct a_t { double x[n]; int32_t n; }": "a_t.x: array size 'n' is not an earlier integer field of a_t",
    "struct a_t { float n; double x[n]; }": "a_t.x: array size 'n' is not an earlier integer field of a_t",
    "struct a_t {\n int32_t n;\n foo_t f; }": ":4: a_t.f: unknown type 'foo_t'",
    "struct a_t { int32_t x; int8_t x; }": "a_t.x: a second field of that name",
    "struct a_t { a_t inner[2]; }": "struct a_t contains itself",
    "struct a_t { int8_t x[0]; }": "struct a_t can encode to no bytes at all",
    "struct a_t { int8_t x[1][1][1][1][1]; }": "5 array dimensions, the bounds check takes 4",
    "struct a_t { int8_t x; /* open": "a /* comment is not closed",
    "enum e_t { A = 1; }": "expected a struct, found 'enum'",
    "struct a_t { int8_t x }": "expected ';' after the field, found '}'",
    "struct a_t { int8_t x;": ":2: the file ends where a field type was expected",
}


def check(ok, what):
    print(("ok  " if ok else "FAIL") + " " + what)
    if not ok:
        fails.append(what)


with tempfile.TemporaryDirectory() as d:
    for text, want in BAD.items():
        src, out = os.path.join(d, "a_t.lcm"), os.path.join(d, "out.hpp")
        with open(src, "w") as f:
            f.write("package p;\n" + text + "\n")
        r = subprocess.run([sys.executable, SCHEMA, "--cpp", out, src], capture_output=True, text=True)
        check(r.returncode == 2 and want in r.stderr and r.stderr.startswith(f"lcm_schema: {src}") and not os.path.exists(out),
              f"refused: {r.stderr.strip()}")
print(f"test_schema: {len(fails)} failed")
sys.exit(1 if fails else 0)
