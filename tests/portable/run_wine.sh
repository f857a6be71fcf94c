#!/usr/bin/env bash
# portable.wine: every shipped FMU (the .fmu files, unpacked into a folder whose name has a
# space and non-ASCII letters) is run by the win64 fmu_loadrun.exe under Wine, which loads
# binaries/win64/<id>.dll and hands it a file:///Z:/... resource URI, and by the linux64
# fmu_loadrun with binaries/linux64/<id>.so; the outputs are compared.
# First libm_ulps says how far the two C libraries' math functions are apart.
#   run_wine.sh FMU_ROOT LOADRUN LIBM_ULPS WIN64_BIN WORKDIR
# (WIN64_BIN: the win64 sub-build's bin/, with fmu_loadrun.exe and libm_ulps.exe)
# Exit 77 (ctest: skipped, with the reason) where Wine or the win64 build is missing. In CI
# (CI=true, which installs Wine) a missing Wine is a failure; a build without win64 binaries
# (AUV_WIN64=OFF: CI's sanitizer builds) is skipped there too.
set -euo pipefail
fmu_root=$1 loadrun=$2 libm_ulps=$3 win64_bin=$4 work=$5
exe=$win64_bin/fmu_loadrun.exe
skip() { echo "SKIP: $*"; exit 77; }
[ -n "$win64_bin" ] && [ -f "$exe" ] || skip "this build has no win64 binaries (AUV_WIN64 is OFF: no x86_64-w64-mingw32-gcc, or a sanitizer build)"
. "$(dirname "$0")/wine.sh"

# The FMUs as a user unpacks them, in a folder with a space and non-ASCII letters.
trees="$work/FMUs (test ä ø)"
unpack_fmus "$trees" REMUS100 NPSAUV2 Autopilot

# The math functions: msvcrt and mingw-w64's libm under Wine against glibc.
wfile=$("$wine" winepath -w "$work/libm.win64" 2>/dev/null)
if ! "$wine" "$win64_bin/libm_ulps.exe" write "$wfile" > "$work/libm.err" 2>&1; then
  cat "$work/libm.err"; echo "FAIL: libm_ulps.exe under Wine"; exit 1
fi
echo "math functions, win64 against linux64 (ULP: unit in the last place):"
"$libm_ulps" compare "$work/libm.win64" | sed 's/^/  /'

. "$(dirname "$0")/runs.sh"
# Tolerance: the two builds differ only in the C library's math functions (above). A
# last-bit difference can change one of CVODE's step-size or order decisions, after which
# both runs are solutions within the solver's error control, apart by up to about its
# tolerance. The vehicle runs therefore use rtol = 1e-10 (runs.sh), where that is bounded
# by atol = 1e-8: measured NPSAUV2 2.0e-8, REMUS100 2.9e-16, Autopilot bit-identical (at the
# default rtol 1e-6 NPSAUV2's gap was 4e-7 to 9e-6, depending on where a decision flips).
# Anything above 1e-7 (ten times atol) is not the solver and fails.
tol=1e-7
under_wine() { local id=$1; shift; "$wine" "$exe" "$("$wine" winepath -w "$trees/$id")" "$@"; }
on_linux() { local id=$1; shift; "$loadrun" "$trees/$id" "$@"; }
compare_all "win64 under Wine" "$tol" under_wine on_linux
