#!/usr/bin/env bash
# Installs every Debian package kinsync needs, the Python venv and the rig's kernel; quick no-op when all are present.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mapfile -t pkgs < <(grep -v '^\s*#' "$here/debian-packages.txt" | grep -v '^\s*$')
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#pkgs[@]} Debian packages present"
else
  echo "deps: installing ${missing[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Python venv with the pinned PyPI packages of python-requirements.txt, made with Debian's python3
# (package python3-venv). Rebuilt when the requirements file or the interpreter changed: the stamp
# holds a hash of both. Test scripts find it the same way: ${KS_VENV:-$HOME/.cache/kinsync/venv}.
venv=${KS_VENV:-$HOME/.cache/kinsync/venv}
req="$here/python-requirements.txt"
stamp="$venv/.kinsync-requirements"
want="$(sha256sum <"$req" | cut -d' ' -f1) $(/usr/bin/python3 -c 'import sys; print(sys.version.split()[0])')"
venv_current() { [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; }
if venv_current; then
  echo "deps: Python venv $venv up to date"
else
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
  exec 9>&-
fi

# The Debian kernel the rig (tools/hil) boots, into the cache.
"$here/../hil/fetch-kernel.sh"
