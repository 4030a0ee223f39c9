#!/usr/bin/env bash
# Fetches the Debian kernel the rig boots (see docs/rig.md).
#
# Resolves the package Debian's linux-image-amd64 currently depends on (never a
# hard-coded version: old ones vanish from the archive), downloads it with
# apt-get download, unpacks it with dpkg -x into
#   ${KS_CACHE:-$HOME/.cache/kinsync}/kernel/<version>/
# copies its modules into /lib/modules/<version> (the guest sees the host's
# root over 9p and loads modules from there) and runs depmod <version>.
# Records the version in kernel/current. Idempotent: a second run only checks.
#
#   tools/hil/fetch-kernel.sh          # fetch or check
#   tools/hil/fetch-kernel.sh --print  # also print the vmlinuz path on stdout (last line)
# Messages go to stderr. Needs root (or sudo) for /lib/modules and depmod.
set -euo pipefail
me=fetch-kernel
say() { echo "$me: $*" >&2; }
die() { echo "$me: error: $*" >&2; exit 1; }
# The archive cannot be reached: keep using the kernel fetched before, if any, or fail.
unreachable() {
  local old
  old=$(cat "$cache/current" 2>/dev/null || true)
  if [ -n "$old" ] && [ -f "$cache/$old/boot/vmlinuz-$old" ] && [ -f "/lib/modules/$old/.kinsync" ]; then
    say "WARNING: $*; keeping the kernel fetched before: $old"
    [ $print -eq 1 ] && echo "$cache/$old/boot/vmlinuz-$old"
    exit 0
  fi
  die "$*"
}
print=0; [ "${1:-}" = --print ] && print=1

cache=${KS_CACHE:-$HOME/.cache/kinsync}/kernel
sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
for tool in apt-cache apt-get dpkg depmod; do
  command -v "$tool" >/dev/null || die "$tool not found (install: apt-get install kmod apt dpkg)"
done

# The linux-image-<version> package linux-image-amd64 depends on, from apt's lists.
resolve() {
  apt-cache depends linux-image-amd64 2>/dev/null \
    | sed -n 's/^ *Depends: *\(linux-image-[0-9][^ ]*\).*/\1/p' | head -n1
}
updated=0
apt_update() {
  say "apt-get update (package lists missing or stale)"
  $sudo apt-get update -q >&2 || unreachable "apt-get update failed: cannot reach the Debian archive (network, proxy or sources.list?)"
  updated=1
}

pkg=$(resolve)
if [ -z "$pkg" ]; then
  apt_update
  pkg=$(resolve)
  [ -n "$pkg" ] || die "apt knows no package linux-image-amd64 (is a Debian amd64 archive in sources.list?)"
fi
ver=${pkg#linux-image-}
kdir=$cache/$ver
vmlinuz=$kdir/boot/vmlinuz-$ver

# Where the package keeps its modules: lib/modules (Debian 12) or usr/lib/modules (merged /usr).
pkg_modules() {
  local d
  for d in "$kdir/lib/modules/$ver" "$kdir/usr/lib/modules/$ver"; do
    [ -d "$d" ] && { echo "$d"; return; }
  done
}

if [ -f "$vmlinuz" ] && [ -n "$(pkg_modules)" ]; then
  say "kernel $ver already in $kdir"
else
  tmp=$(mktemp -d "${TMPDIR:-/tmp}/ks-kernel.XXXXXX")
  trap 'rm -rf "$tmp"' EXIT
  # apt drops privileges to _apt for downloads: let it write into the folder.
  [ "$(id -u)" -eq 0 ] && id _apt >/dev/null 2>&1 && chown _apt "$tmp"
  say "downloading $pkg (apt-get download)"
  if ! (cd "$tmp" && apt-get download -q "$pkg" >&2); then
    # The lists may name a version the archive already dropped: refresh once.
    [ $updated -eq 1 ] && unreachable "apt-get download $pkg failed: cannot reach the Debian archive (network, proxy or sources.list?)"
    apt_update
    newpkg=$(resolve)
    [ -n "$newpkg" ] || die "apt knows no package linux-image-amd64 after apt-get update"
    if [ "$newpkg" != "$pkg" ]; then
      say "linux-image-amd64 now depends on $newpkg"
      exec "$0" "$@"
    fi
    (cd "$tmp" && apt-get download -q "$pkg" >&2) \
      || unreachable "apt-get download $pkg failed: cannot reach the Debian archive (network, proxy or sources.list?)"
  fi
  deb=$(ls "$tmp"/*.deb)
  say "unpacking $(basename "$deb") into $kdir"
  rm -rf "$kdir.part"; mkdir -p "$kdir.part"
  dpkg -x "$deb" "$kdir.part"
  [ -f "$kdir.part/boot/vmlinuz-$ver" ] || die "$(basename "$deb") holds no boot/vmlinuz-$ver"
  rm -rf "$kdir"; mv "$kdir.part" "$kdir"
  [ -n "$(pkg_modules)" ] || die "$(basename "$deb") holds no modules for $ver"
fi

# Modules on the host's /lib/modules, where the guest looks for them.
src=$(pkg_modules)
dst=/lib/modules/$ver
# .kinsync marks a copy that finished (an interrupted one is redone).
if [ -f "$dst/modules.dep" ] && [ -f "$dst/.kinsync" ]; then
  say "modules already in $dst (depmod done)"
else
  say "copying modules to $dst, depmod $ver"
  $sudo mkdir -p /lib/modules
  $sudo rm -rf "$dst"
  $sudo cp -a "$src" "$dst"
  $sudo depmod "$ver"
  $sudo touch "$dst/.kinsync"
fi

echo "$ver" >"$cache/current.tmp" && mv "$cache/current.tmp" "$cache/current"
say "kernel $ver ready: $vmlinuz"
[ $print -eq 1 ] && echo "$vmlinuz"
exit 0
