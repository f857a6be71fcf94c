# Sourced by run_old_glibc.sh and run_wine.sh: the runs every shipped FMU makes elsewhere
# and on this machine, and how two runs are compared.
# One run per FMU: name, stop time, then the settings and outputs fmu_loadrun takes. The
# vehicles run at rtol 1e-10, so that a flipped step decision moves them apart by no more
# than atol (run_wine.sh).
vehicle_out="x y z phi theta psi u v w p q r U"
runs=(
  "REMUS100 60 trim_speed=1.54 delta_r=0.1 delta_s=0.05 rtol=1e-10 $vehicle_out"
  "NPSAUV2 60 trim_speed=1.5 delta_r=0.1 rtol=1e-10 $vehicle_out"
  "Autopilot 20 depth_cmd=8 heading_cmd=1 speed_cmd=1.5 z=2 psi=0 U=1.2 delta_r delta_s n theta_ref psi_ref"
)

# compare_runs ID WHERE OTHER.csv HERE.csv TOL: prints the verdict; returns 1 above TOL.
# The difference is relative to max(|a|, 1), over every output and step.
compare_runs() {
  local id=$1 where=$2 a=$3 b=$4 tol=$5 rows diff
  rows=$(($(wc -l < "$b") - 1))
  if [ "$(wc -l < "$a")" != "$(wc -l < "$b")" ]; then
    echo "FAIL: $id: $where gives $(($(wc -l < "$a") - 1)) steps, this machine $rows"
    return 1
  fi
  if cmp -s "$a" "$b"; then
    echo "$id: $rows steps in $where, bit-identical to this machine"
    return 0
  fi
  if ! diff=$(paste -d, "$a" "$b" | awk -F, -v tol="$tol" '
      NR == 1 { n = NF / 2; next }
      { for (i = 1; i <= n; i++) { a = $i; b = $(i + n); d = a - b; if (d < 0) d = -d
          s = (a < 0 ? -a : a); if (s < 1) s = 1; if (d / s > m) m = d / s } }
      END { printf "%.3g", m; exit (m > tol) }'); then
    echo "FAIL: $id differs between $where and this machine by $diff (relative), above $tol"
    return 1
  fi
  echo "$id: $rows steps in $where, largest relative difference $diff (<= $tol)"
}

# compare_all WHERE TOL OTHER HERE: every run, once with the function OTHER and once with
# HERE (each called as FN ID STOP STEP SETTINGS-AND-OUTPUTS..., CSV on stdout; 0.05 s steps),
# outputs in $work;
# returns 1 if any run failed or differed.
compare_all() {
  local where=$1 tol=$2 other=$3 here=$4 status=0 r id stop
  for r in "${runs[@]}"; do
    set -- $r
    id=$1 stop=$2
    shift 2
    if ! "$other" "$id" "$stop" 0.05 "$@" > "$work/$id.other.csv" 2> "$work/$id.other.err"; then
      echo "FAIL: $id does not run in $where:"; cat "$work/$id.other.err"; status=1; continue
    fi
    if ! "$here" "$id" "$stop" 0.05 "$@" > "$work/$id.here.csv" 2> "$work/$id.here.err"; then
      echo "FAIL: $id does not run on the build machine:"; cat "$work/$id.here.err"; status=1; continue
    fi
    compare_runs "$id" "$where" "$work/$id.other.csv" "$work/$id.here.csv" "$tol" || status=1
  done
  return $status
}
