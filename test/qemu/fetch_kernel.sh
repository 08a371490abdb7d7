#!/bin/sh
# Downloads Debian 12's current kernel package (what linux-image-amd64 depends on)
# into CACHE_DIR with `apt-get download` and unpacks it with dpkg-deb; never installs
# it. Prints the unpacked root. Exit 77 (skip) when no package can be had.
#
#   fetch_kernel.sh CACHE_DIR
set -eu
cache=$1
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
skip() { echo "SKIP: $*" >&2; exit 77; }

if [ -d "$cache/root/boot" ] && ls "$cache"/root/boot/vmlinuz-* >/dev/null 2>&1; then
  echo "$cache/root"
  exit 0
fi
command -v apt-get >/dev/null 2>&1 || skip "no apt-get to download the kernel package"
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[0-9].*\)$/\1/p' | head -n1)
[ -n "$pkg" ] || skip "apt-cache knows no linux-image-amd64 (run apt-get update)"
(cd "$cache" && apt-get download "$pkg" >"$cache/download.log" 2>&1) ||
  skip "apt-get download $pkg failed: $(tail -n1 "$cache/download.log")"
rm -rf "$cache/root.tmp"
if ! dpkg-deb -x "$cache/$pkg"_*.deb "$cache/root.tmp"; then
  rm -f "$cache/$pkg"_*.deb  # a truncated download: fetch it again next time
  echo "dpkg-deb could not unpack $pkg" >&2
  exit 1
fi
mv "$cache/root.tmp" "$cache/root"
echo "$cache/root"
