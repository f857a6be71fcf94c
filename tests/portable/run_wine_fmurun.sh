#!/usr/bin/env bash
# portable.wine_fmurun: the win64 fmurun.exe under Wine against the linux64 fmurun.
#   1. The default manoeuvre (the README's first command, target demo: REMUS 100 + Autopilot
#      SSP, options DEMO_ARGS): fmurun.exe runs the .ssp (its FMUs' binaries/win64 DLLs) from
#      a folder with a space and non-ASCII letters; its CSV is compared column by column with
#      the linux64 fmurun's CSV of the same run.
#   2. REMUS100 unpacked in that folder, a CRLF input CSV beside it and a CRLF coefficient file
#      in its resources/: compared with the linux64 run of the same FMU with the LF files.
#   3. Bad input (a missing FMU, a bad input cell, --plot without gnuplot): the same message
#      and exit status as fmurun on linux64 (--plot: the Windows wording, exit 2).
#   4. --plot from the unpacked fmurun-<version>-win64.zip with a stand-in gnuplot.exe on
#      PATH: the arguments gnuplot gets (quoting, the plot script found beside the .exe).
#   run_wine_fmurun.sh FMU_ROOT FMURUN WIN64_BIN SOURCE_DIR WORKDIR ZIP -- DEMO_ARGS...
# Exit 77 (ctest: skipped, with the reason) without Wine or without the win64 build; in CI
# (CI=true) a missing Wine fails (wine.sh).
set -euo pipefail
fmu_root=$1 fmurun=$2 win64_bin=$3 src=$4 work=$5 zip=$6
shift 6
[ "${1:-}" = "--" ] && shift
demo_args=("$@")
exe=$win64_bin/fmurun.exe
skip() { echo "SKIP: $*"; exit 77; }
[ -n "$win64_bin" ] && [ -f "$exe" ] || skip "this build has no win64 fmurun.exe (AUV_WIN64 is OFF: no x86_64-w64-mingw32-gcc, or a sanitizer build)"
. "$(dirname "$0")/wine.sh"
status=0
fail() { echo "FAIL: $*"; status=1; }
winpath() { "$wine" winepath -w "$1" 2> /dev/null; }
win() { "$wine" "$exe" "$@"; }

# Tolerances (differences relative to max(|value|, 1), per column over all rows). The two
# builds differ only in the C library's math functions (1-2 ULP per call, measured by
# portable.wine); fmurun's own arithmetic, CSV parsing and printing (mingw-w64's C99 printf
# and strtod) are the same.
# - The manoeuvre agrees to 2e-13 up to t = 50 s (measured 1.7e-13 at the default rtol,
#   1.9e-13 at rtol 1e-10): tol_early = 1e-11. From about 53 s, with the heading settled at
#   180 deg (where psi wraps between -pi and +pi) and the heading loop chattering (the rudder
#   alternates from step to step), a last-bit difference grows to 1e-6 within 3 s: on
#   linux64 alone a start depth 1 ULP off (z0 = 2 -+ 2.2e-16) moves the end of the run by
#   1.9e-6 (default rtol) and 2.1e-6 (rtol 1e-10). Measured win64 against linux64: 2.6e-6
#   (default rtol) and 7.3e-7 (rtol 1e-10), both in the last 7 s. tol_demo = 1e-5, five
#   times that sensitivity, for the whole run.
# - REMUS100 open loop with the CRLF files at rtol 1e-10: measured 4.3e-16; tol_tight = 1e-7
#   (ten times atol 1e-8, the bound a flipped CVODE step decision stays within, as in
#   portable.wine).
tol_early=1e-11
t_early=50
tol_demo=1e-5
tol_tight=1e-7

# compare_csv WHAT WINDOWS.csv LINUX.csv TOL [T TOL_T]: same header and rows; every column
# within TOL, and within TOL_T in the rows up to time T.
compare_csv() {
  local what=$1 a=$2 b=$3 tol=$4 t_split=${5:--1} tol_split=${6:-0} out
  if [ "$(head -n 1 "$a")" != "$(head -n 1 "$b")" ]; then
    fail "$what: the headers differ: $(head -n 1 "$a") / $(head -n 1 "$b")"; return
  fi
  if [ "$(wc -l < "$a")" != "$(wc -l < "$b")" ]; then
    fail "$what: win64 gives $(($(wc -l < "$a") - 1)) rows, linux64 $(($(wc -l < "$b") - 1))"; return
  fi
  if grep -q $'\r' "$a"; then fail "$what: fmurun.exe wrote CR LF line ends (LF expected)"; return; fi
  if cmp -s "$a" "$b"; then echo "$what: $(($(wc -l < "$b") - 1)) rows, bit-identical"; return; fi
  if ! out=$(paste -d, "$a" "$b" | awk -F, -v tol="$tol" -v ts="$t_split" -v tols="$tol_split" '
      NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) name[i] = $i; next }
      { for (i = 1; i <= n; i++) { x = $i; y = $(i + n); d = x - y; if (d < 0) d = -d
          s = (x < 0 ? -x : x); if (s < 1) s = 1; if (d / s > m[i]) m[i] = d / s
          if ($1 <= ts && d / s > early) early = d / s } }
      END { worst = 0
        for (i = 1; i <= n; i++) { if (m[i] > worst) worst = m[i]
          if (m[i] > 0) printf "  %-24s %.3g\n", name[i], m[i] }
        if (ts >= 0) printf "  up to t = %s s: largest %.3g (<= %s)\n", ts, early, tols
        printf "largest %.3g\n", worst; exit (worst > tol || (ts >= 0 && early > tols)) }'); then
    echo "$out"; fail "$what: differs between win64 and linux64 above $tol (or above $tol_split up to t = $t_split s)"; return
  fi
  echo "$what: $(($(wc -l < "$b") - 1)) rows; columns that differ (relative):"
  echo "$out" | sed '$d'
  echo "  $(echo "$out" | tail -n 1) (<= $tol)"
}

dir="$work/Läufe (test ä ø)"
rm -rf "$dir" "$work/linux" && mkdir -p "$dir" "$work/linux"

# 1. The default manoeuvre, as the README runs it and once more at rtol 1e-10.
[ -f "$fmu_root/REMUS100_autopilot.ssp" ] || { echo "FAIL: $fmu_root/REMUS100_autopilot.ssp not built"; exit 1; }
cp "$fmu_root/REMUS100_autopilot.ssp" "$dir/REMUS100 autopilot.ssp"
# manoeuvre NAME TOL [OPTIONS...]: the run by fmurun.exe and by fmurun, compared.
manoeuvre() {
  local name=$1 tol=$2
  shift 2
  if ! win --system "$(winpath "$dir/REMUS100 autopilot.ssp")" "${demo_args[@]}" "$@" \
      --output "$(winpath "$dir/$name.csv")" > "$work/$name.win.out" 2>&1; then
    cat "$work/$name.win.out"; fail "$name: does not run under Wine"
  elif ! "$fmurun" --system "$fmu_root/REMUS100_autopilot.ssp" "${demo_args[@]}" "$@" \
      --output "$work/linux/$name.csv" > "$work/$name.linux.out" 2>&1; then
    cat "$work/$name.linux.out"; fail "$name: does not run on linux64"
  else
    compare_csv "$name (REMUS100 + Autopilot SSP${*:+, $*})" "$dir/$name.csv" "$work/linux/$name.csv" "$tol" \
      "$t_early" "$tol_early"
  fi
}
manoeuvre "default manoeuvre" "$tol_demo"
manoeuvre "default manoeuvre, rtol 1e-10" "$tol_demo" --tolerance 1e-10

# 1b. The same system as an unpacked SystemStructure.ssd, given by its Windows path, whose
# sources are Windows spellings: the vehicle a file:///Z:/... URI (percent-encoded), the
# autopilot relative to the .ssd's folder; the first 20 s against the linux64 run of the .ssp.
# And once with the autopilot as a drive path Z:/... (it must load and run).
mkdir -p "$dir/system"
cp "$fmu_root/REMUS100.fmu" "$fmu_root/Autopilot.fmu" "$dir/"
vehicle_uri="file:///$(winpath "$dir/REMUS100.fmu" | tr '\\' / | sed 's/ /%20/g; s/(/%28/g; s/)/%29/g')"
autopilot_path=$(winpath "$dir/Autopilot.fmu" | tr '\\' /)
sed -e "s|source=\"resources/REMUS100.fmu\"|source=\"$vehicle_uri\"|" \
    -e "s|source=\"resources/Autopilot.fmu\"|source=\"../Autopilot.fmu\"|" \
    "$src/fmu/ssp/SystemStructure.ssd" > "$dir/system/SystemStructure.ssd"
grep -q "$vehicle_uri" "$dir/system/SystemStructure.ssd" || { echo "FAIL: the .ssd was not rewritten"; exit 1; }
mkdir -p "$dir/system2"
sed -e "s|source=\"../Autopilot.fmu\"|source=\"$autopilot_path\"|" "$dir/system/SystemStructure.ssd" \
    > "$dir/system2/SystemStructure.ssd"
if win --system "$(winpath "$dir/system2/SystemStructure.ssd")" --stop 1 > /dev/null 2> "$work/ssd2.err"; then
  echo "SystemStructure.ssd with a drive-path source ($autopilot_path): runs"
else
  cat "$work/ssd2.err"; fail "an .ssd with a drive-path source does not run"
fi
if ! win --system "$(winpath "$dir/system/SystemStructure.ssd")" "${demo_args[@]}" --stop 20 \
    --output "$(winpath "$dir/ssd.csv")" > "$work/ssd.win.out" 2>&1; then
  cat "$work/ssd.win.out"; fail "the .ssd with Windows sources does not run under Wine"
elif ! "$fmurun" --system "$fmu_root/REMUS100_autopilot.ssp" "${demo_args[@]}" --stop 20 \
    --output "$work/linux/ssd.csv" > "$work/ssd.linux.out" 2>&1; then
  cat "$work/ssd.linux.out"; fail "the manoeuvre to 20 s does not run on linux64"
else
  compare_csv "SystemStructure.ssd, sources file:///Z:/... and ../Autopilot.fmu (20 s)" "$dir/ssd.csv" "$work/linux/ssd.csv" \
    "$tol_early"
fi

# 2. CRLF input and coefficient file, an unpacked FMU in the non-ASCII folder.
mkdir -p "$dir/REMUS100" "$work/linux/REMUS100"
(cd "$dir/REMUS100" && cmake -E tar xf "$fmu_root/REMUS100.fmu")
(cd "$work/linux/REMUS100" && cmake -E tar xf "$fmu_root/REMUS100.fmu")
sed 's/$/\r/' "$src/tests/scenarios/remus100_manoeuvre_in.csv" > "$dir/fins (CRLF).csv"
sed 's/$/\r/' "$src/resources/remus100.xml" > "$dir/REMUS100/resources/remus100 crlf.xml"
cp "$src/tests/scenarios/remus100_manoeuvre_in.csv" "$work/linux/fins.csv"
cp "$src/resources/remus100.xml" "$work/linux/REMUS100/resources/remus100 crlf.xml"
grep -q $'\r' "$dir/fins (CRLF).csv" || { echo "FAIL: the CRLF input was not made"; exit 1; }
run_args=(--stop 60 --step 0.1 --tolerance 1e-10 --set trim_speed=1.54 --set z0=5
          --set "coefficient_file=remus100 crlf.xml")
if ! win "${run_args[@]}" --input "$(winpath "$dir/fins (CRLF).csv")" --output "$(winpath "$dir/crlf.csv")" \
    "$(winpath "$dir/REMUS100")" > "$work/crlf.win.out" 2>&1; then
  cat "$work/crlf.win.out"; fail "the CRLF run does not run under Wine"
elif ! "$fmurun" "${run_args[@]}" --input "$work/linux/fins.csv" --output "$work/linux/crlf.csv" \
    "$work/linux/REMUS100" > "$work/crlf.linux.out" 2>&1; then
  cat "$work/crlf.linux.out"; fail "the LF run does not run on linux64"
else
  compare_csv "REMUS100, CRLF input and coefficient file" "$dir/crlf.csv" "$work/linux/crlf.csv" "$tol_tight"
fi

# The CSV on standard output has LF line ends too, the same bytes as --output writes.
(cd "$dir" && win --stop 1 --tolerance 1e-10 REMUS100 > stdout.csv 2> /dev/null) || fail "fmurun.exe with the CSV on stdout failed"
(cd "$dir" && win --stop 1 --tolerance 1e-10 --output stdout_file.csv REMUS100 2> /dev/null) || fail "fmurun.exe --output failed"
cmp -s "$dir/stdout.csv" "$dir/stdout_file.csv" && echo "CSV on stdout: the bytes of --output (LF line ends)" ||
  fail "the CSV on stdout differs from --output's file (CR LF?)"

# 2b. A sweep in Windows threads into a non-ASCII folder: the rows as on linux64, and every
# log line of a run whole and prefixed (the line streams of port_line_open).
printf 'delta_r [deg],trim_speed\r\n5,1.5\r\n10,1.5\r\n-5,1.4\r\n' > "$dir/table.csv"
# 2 s: the open-loop REMUS 100 turns grow a last-bit difference to 1e-6 by 5 s
sweep_args=(--jobs 2 --stop 2 --tolerance 1e-10 --no-timing --fmu-logging)
if ! win --sweep "$(winpath "$dir/table.csv")" "${sweep_args[@]}" --output-dir "$(winpath "$dir/sweep ä")" \
    "$(winpath "$dir/REMUS100")" > /dev/null 2> "$work/sweep.win.err"; then
  tail -n 5 "$work/sweep.win.err"; fail "the sweep does not run under Wine"
elif ! "$fmurun" --sweep "$dir/table.csv" "${sweep_args[@]}" --output-dir "$work/linux/sweep" \
    "$work/linux/REMUS100" > /dev/null 2> "$work/sweep.linux.err"; then
  tail -n 5 "$work/sweep.linux.err"; fail "the sweep does not run on linux64"
else
  for r in 1 2 3; do
    compare_csv "sweep row $r" "$dir/sweep ä/run_$r.csv" "$work/linux/sweep/run_$r.csv" "$tol_tight"
  done
  bad=$(tr -d '\r' < "$work/sweep.win.err" | grep -Ev '^\[run_[123]\] |^fmurun: 3 runs: 3 ok' | head -n 3 || true)
  [ -z "$bad" ] || fail "sweep log lines without their run's prefix: $bad"
  grep -q 'fmurun: 3 runs: 3 ok, 0 failed' "$work/sweep.win.err" || fail "the sweep's last line is missing"
fi

# 3. Bad input: message (CR LF of the Windows console stripped) and exit status as on linux64.
printf 'time,delta_r\r\n0,0\r\n1,abc\r\n' > "$dir/bad input.csv"
cp "$dir/bad input.csv" "$work/linux/bad input.csv"
cp "$fmu_root/REMUS100.fmu" "$dir/REMUS100.fmu"
cp "$fmu_root/REMUS100.fmu" "$work/linux/REMUS100.fmu"
same_error() {
  local what=$1 want=$2 wrc lrc
  shift 2
  set +e
  (cd "$dir" && win "$@" > /dev/null 2> "$work/err.win")
  wrc=$?
  (cd "$work/linux" && "$fmurun" "$@" > /dev/null 2> "$work/err.linux")
  lrc=$?
  set -e
  tr -d '\r' < "$work/err.win" > "$work/err.win.lf"
  if [ "$wrc" != "$want" ] || [ "$lrc" != "$want" ]; then
    fail "$what: exit status win64 $wrc, linux64 $lrc (expected $want)"
  elif ! cmp -s "$work/err.win.lf" "$work/err.linux"; then
    fail "$what: the messages differ:"; diff "$work/err.win.lf" "$work/err.linux" || true
  else
    echo "$what: exit $want on both, the same message: $(head -n 1 "$work/err.linux")"
  fi
}
same_error "missing FMU" 3 --stop 1 "no such.fmu"
same_error "bad input cell" 3 --stop 2 --input "bad input.csv" REMUS100.fmu
# The hostile and broken archives of the fuzz corpus (traversal, links, bombs, bad CRC, ...).
cp -r "$src/tests/fuzz/corpus/zip" "$dir/zips"
cp -r "$src/tests/fuzz/corpus/zip" "$work/linux/zips"
for z in "$dir"/zips/*.zip; do
  same_error "zip corpus $(basename "$z")" 3 --stop 0.1 "zips/$(basename "$z")"
done
# An .ssp whose sources leave the archive in Windows spellings is refused (on Windows '\' is
# a separator and \\server\share a path).
for bad in 'resources\..\..\REMUS100.fmu' '\\server\share\REMUS100.fmu' 'C:/REMUS100.fmu'; do
  rm -rf "$work/hostile" && mkdir -p "$work/hostile"
  sed "s|source=\"resources/REMUS100.fmu\"|source=\"${bad//\\/\\\\}\"|" "$src/fmu/ssp/SystemStructure.ssd" \
    > "$work/hostile/SystemStructure.ssd"
  grep -qF "source=\"$bad\"" "$work/hostile/SystemStructure.ssd" || { echo "FAIL: the hostile .ssd was not made"; exit 1; }
  (cd "$work/hostile" && cmake -E tar cf ../hostile.ssp --format=zip SystemStructure.ssd)
  set +e
  win --system "$(winpath "$work/hostile.ssp")" --stop 1 > /dev/null 2> "$work/hostile.err"
  rc=$?
  set -e
  if [ "$rc" = 3 ] && grep -Eq 'leaves the .ssp archive|is an absolute path' "$work/hostile.err"; then
    echo "hostile .ssp source $bad: refused, $(tr -d '\r' < "$work/hostile.err" | sed 's/.*): //')"
  else
    cat "$work/hostile.err"; fail "hostile .ssp source $bad: exit $rc (expected 3, refused)"
  fi
done
# Every temporary folder fmurun.exe made is gone (%TEMP% of the Wine prefix).
left=$(find "$WINEPREFIX/drive_c" -maxdepth 8 -name 'fmurun-*' 2> /dev/null | head -n 3)
[ -z "$left" ] || fail "fmurun.exe left temporary folders: $left"

# --plot: without gnuplot on PATH fmurun.exe says how to get it and runs nothing (exit 2).
set +e
(cd "$dir" && PATH=/usr/bin:/bin WINEPATH= win --stop 1 --output p.csv --plot p.png REMUS100.fmu \
  > /dev/null 2> "$work/plot.err")
rc=$?
set -e
if [ "$rc" != 2 ] || ! grep -q 'gnuplot is not on PATH (install gnuplot for Windows' "$work/plot.err"; then
  cat "$work/plot.err"; fail "--plot without gnuplot: exit $rc (expected 2 and the Windows message)"
elif [ -e "$dir/p.csv" ]; then
  fail "--plot without gnuplot ran the FMU anyway"
else
  echo "--plot without gnuplot: exit 2, $(tr -d '\r' < "$work/plot.err")"
fi
# 4. --plot: what fmurun.exe, unpacked from the zip, starts gnuplot with.
[ -f "$zip" ] || { echo "FAIL: $zip not built"; exit 1; }
mkdir -p "$dir/fmurun zip"
(cd "$dir/fmurun zip" && cmake -E tar xf "$zip")
rm -f "$work/gnuplot.log"
csv_w=$(winpath "$dir/it's a run.csv") png_w=$(winpath "$dir/plot ä.png")
if ! (cd "$dir" && WINEPATH=$(winpath "$win64_bin/fake") FAKE_GNUPLOT_LOG=$work/gnuplot.log FMURUN_PLOT_SCRIPT= \
    "$wine" "$dir/fmurun zip/bin/fmurun.exe" --stop 1 --output "$csv_w" --plot "$png_w" REMUS100.fmu \
    > /dev/null 2> "$work/plot.err"); then
  cat "$work/plot.err"; fail "--plot with gnuplot on PATH failed"
else
  script_w="$(winpath "$dir/fmurun zip/bin" | tr '\\' /)/../share/fmurun/plot_run.gp"
  want=$(printf 'gnuplot\n-e\ncsv=%s; png=%s; prefix=%s\n%s' "'${csv_w//\'/\'\'}'" "'$png_w'" "''" "$script_w")
  got=$(tr -d '\r' < "$work/gnuplot.log" 2> /dev/null || true)
  got=${got/#*gnuplot.exe/gnuplot} # argv[0] as the child sees it
  if [ "$got" != "$want" ]; then
    fail "--plot: gnuplot was started with"; echo "$got"; echo "expected:"; echo "$want"
  else
    echo "--plot: gnuplot started with -e \"csv=...; png=...; prefix=''\" and the zip's plot_run.gp, quoted intact"
  fi
fi
[ "$status" = 0 ] && echo "PASS"
exit "$status"
