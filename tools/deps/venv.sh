#!/usr/bin/env bash
# venv.sh VENV REQUIREMENTS: makes VENV, with Debian's python3 (package python3-venv), holding the pinned
# PyPI packages of REQUIREMENTS; quick no-op when it is current. Rebuilt when the requirements file or
# the interpreter changed: the stamp holds a hash of both.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 VENV REQUIREMENTS" >&2; exit 2; }
venv=$1 req=$2
stamp="$venv/.kinsync-requirements"
want="$(sha256sum <"$req" | cut -d' ' -f1) $(/usr/bin/python3 -c 'import sys; print(sys.version.split()[0])')"
venv_current() { [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; }
if venv_current; then
  echo "deps: Python venv $venv up to date"
  exit 0
fi
# one builder at a time (parallel makes run this script together); the others wait, then find it done
mkdir -p "$(dirname "$venv")"
exec 9>"$venv.lock"
flock 9
if venv_current; then
  echo "deps: Python venv $venv up to date"
else
  echo "deps: Python venv $venv: installing $(grep -v '^\s*#' "$req" | sed 's/#.*//' | xargs)"
  rm -f "$stamp"
  /usr/bin/python3 -m venv --clear "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req"
  echo "$want" >"$stamp"
fi
