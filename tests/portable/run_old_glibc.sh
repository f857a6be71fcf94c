#!/usr/bin/env bash
# portable.debian11: every shipped FMU (the .fmu files, unpacked) is loaded and run by
# fmu_loadrun inside a bare Debian 11 root (debootstrap minbase: glibc 2.31, separate
# libpthread and libdl, no libxml2, no SUNDIALS), and its outputs are compared with the same
# run on the build machine.
#   run_old_glibc.sh FMU_ROOT LOADRUN WORKDIR
# Exit 77 (ctest: skipped, with the reason) where it cannot run: not root, no debootstrap,
# or no Debian mirror in the apt configuration. In CI (CI=true) those are failures.
set -euo pipefail
fmu_root=$1 loadrun=$2 work=$3
skip() {
  if [ "${CI:-}" = "true" ]; then echo "FAIL (CI): $*"; exit 1; fi
  echo "SKIP: $*"; exit 77
}
[ "$(uname -m)" = "x86_64" ] || skip "only for x86_64 Linux"
[ "$(id -u)" -eq 0 ] || skip "needs root (chroot into the Debian 11 root)"
command -v debootstrap >/dev/null || skip "debootstrap is not installed (apt-get install debootstrap)"

# The Debian mirror this machine's apt uses (deb822 or one-line form).
mirror=$(awk '/^URIs:/ { print $2; exit }' /etc/apt/sources.list.d/*.sources 2>/dev/null || true)
[ -n "$mirror" ] || mirror=$(awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i ~ /^(https?|file):/) { print $i; exit } }' \
                               /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null || true)
[ -n "$mirror" ] || skip "no Debian mirror found in the apt configuration"

root=$work/bullseye-root
mkdir -p "$work"
if [ ! -f "$root/.auv-root-complete" ]; then
  rm -rf "$root"
  echo "creating a Debian 11 minbase root (once per build folder, about a minute)"
  if ! debootstrap --variant=minbase bullseye "$root" "$mirror" > "$work/debootstrap.log" 2>&1; then
    tail -n 15 "$work/debootstrap.log"
    skip "debootstrap of Debian 11 from $mirror failed (log: $work/debootstrap.log)"
  fi
  touch "$root/.auv-root-complete"
fi

glibc=$(chroot "$root" /bin/sh -c 'ldd --version 2>/dev/null | head -n 1' | awk '{ print $NF }')
echo "Debian 11 root: glibc $glibc"
case $glibc in
  2.2[89]|2.3[0-3]) ;;
  *) echo "FAIL: the root's glibc is $glibc; expected one older than 2.34"; exit 1 ;;
esac
found=$(find "$root/usr/lib" "$root/lib" -name 'libxml2.so*' -o -name 'libsundials*' 2>/dev/null | head -n 3)
if [ -n "$found" ]; then echo "FAIL: the root is not bare: $found"; exit 1; fi

# Unpack the shipped archives twice: into the root, and beside it for the reference run.
rm -rf "$root/opt/auv" "$work/host"
mkdir -p "$root/opt/auv" "$work/host"
cp "$loadrun" "$root/opt/auv/fmu_loadrun"
for id in REMUS100 NPSAUV2 Autopilot; do
  [ -f "$fmu_root/$id.fmu" ] || { echo "FAIL: $fmu_root/$id.fmu not built"; exit 1; }
  for dest in "$root/opt/auv/$id" "$work/host/$id"; do
    mkdir -p "$dest"
    (cd "$dest" && cmake -E tar xf "$fmu_root/$id.fmu")
  done
done

. "$(dirname "$0")/runs.sh"
# Tolerance: the two runs differ only in the C library's math functions (glibc 2.31 against
# this machine's); 1e-9 relative (to max(|a|, 1)) is far above what last-bit differences
# grow to over these runs and far below any physical difference.
tol=1e-9
in_root() { local id=$1; shift; chroot "$root" /opt/auv/fmu_loadrun "/opt/auv/$id" "$@"; }
on_host() { local id=$1; shift; "$loadrun" "$work/host/$id" "$@"; }
compare_all "Debian 11 (glibc $glibc)" "$tol" in_root on_host
