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

# Python venv with the pinned PyPI packages of python-requirements.txt (venv.sh). Test scripts find it
# the same way: ${KS_VENV:-$HOME/.cache/kinsync/venv}.
"$here/venv.sh" "${KS_VENV:-$HOME/.cache/kinsync/venv}" "$here/python-requirements.txt"

# The Debian kernel the rig (tools/hil) boots, into the cache.
"$here/../hil/fetch-kernel.sh"
