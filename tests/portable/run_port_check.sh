#!/usr/bin/env bash
# fmu.port_checks (linux64) and portable.wine_fmu (win64 under Wine): fmu_port_check on
# REMUS100.fmu unpacked into a folder whose name has a space and non-ASCII letters.
#   run_port_check.sh FMU_ROOT PROGRAM "" WORKDIR        linux64
#   run_port_check.sh FMU_ROOT WIN64_BIN wine WORKDIR    win64 (WIN64_BIN/fmu_port_check.exe)
# Exit 77 (skipped, with the reason) for win64 without a win64 build or without Wine (in CI
# a missing Wine fails; see wine.sh).
set -euo pipefail
fmu_root=$1 prog=$2 mode=$3 work=$4
if [ "$mode" != wine ]; then
  tree="$work/FMU (test ä ø)/REMUS100"
  rm -rf "$work" && mkdir -p "$tree" "$work/out"
  (cd "$tree" && cmake -E tar xf "$fmu_root/REMUS100.fmu")
  exec "$prog" "$tree" "$work/out"
fi
[ -n "$prog" ] && [ -f "$prog/fmu_port_check.exe" ] ||
  { echo "SKIP: this build has no win64 binaries (AUV_WIN64 is OFF: no x86_64-w64-mingw32-gcc, or a sanitizer build)"; exit 77; }
. "$(dirname "$0")/wine.sh"
trees="$work/FMU (test ä ø)"
unpack_fmus "$trees" REMUS100
mkdir -p "$work/out"
exec "$wine" "$prog/fmu_port_check.exe" "$("$wine" winepath -w "$trees/REMUS100")" \
  "$("$wine" winepath -w "$work/out")"
