"""Shared by the report tests: where things are, and check() that prints each result and keeps the
failures (done() ends the test with them)."""
import os
import sys

BUILD = os.environ.get("BUILD", "build")
VENV = os.environ.get("KS_VENV") or os.path.join(os.path.expanduser("~"), ".cache", "kinsync", "venv")
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
fails = []


def check(ok, what):
    print(("ok  " if ok else "FAIL") + " " + what)
    if not ok:
        fails.append(what)


def done(name):
    print(f"{name}: {len(fails)} failed")
    sys.exit(1 if fails else 0)
