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

# One run per FMU: name, stop time, then the settings and outputs fmu_loadrun takes.
vehicle_out="x y z phi theta psi u v w p q r U"
runs=(
  "REMUS100 60 trim_speed=1.54 delta_r=0.1 delta_s=0.05 $vehicle_out"
  "NPSAUV2 60 trim_speed=1.5 delta_r=0.1 $vehicle_out"
  "Autopilot 20 depth_cmd=8 heading_cmd=1 speed_cmd=1.5 z=2 psi=0 U=1.2 delta_r delta_s n theta_ref psi_ref"
)
# Tolerance: the two runs differ only in the C library's math functions (glibc 2.31 against
# this machine's); 1e-9 relative (to max(|a|, 1)) is far above what last-bit differences
# grow to over these runs and far below any physical difference.
tol=1e-9
status=0
for r in "${runs[@]}"; do
  set -- $r
  id=$1 stop=$2; shift 2
  if ! chroot "$root" /opt/auv/fmu_loadrun "/opt/auv/$id" "$stop" 0.05 "$@" > "$work/$id.old.csv" 2> "$work/$id.old.err"; then
    echo "FAIL: $id does not run in the Debian 11 root:"; cat "$work/$id.old.err"; status=1; continue
  fi
  "$loadrun" "$work/host/$id" "$stop" 0.05 "$@" > "$work/$id.new.csv" 2> "$work/$id.new.err" ||
    { echo "FAIL: $id does not run on the build machine:"; cat "$work/$id.new.err"; status=1; continue; }
  rows=$(($(wc -l < "$work/$id.new.csv") - 1))
  if cmp -s "$work/$id.old.csv" "$work/$id.new.csv"; then
    echo "$id: $rows steps in Debian 11 (glibc $glibc), bit-identical to this machine"
    continue
  fi
  if ! diff=$(paste -d, "$work/$id.old.csv" "$work/$id.new.csv" | awk -F, -v tol="$tol" '
      NR == 1 { n = NF / 2; next }
      { for (i = 1; i <= n; i++) { a = $i; b = $(i + n); d = a - b; if (d < 0) d = -d
          s = (a < 0 ? -a : a); if (s < 1) s = 1; if (d / s > m) m = d / s } }
      END { printf "%.3g", m; exit (m > tol) }'); then
    echo "FAIL: $id differs between Debian 11 and this machine by $diff (relative), above $tol"
    status=1
  else
    echo "$id: $rows steps in Debian 11 (glibc $glibc), largest relative difference $diff (<= $tol)"
  fi
done
exit $status
