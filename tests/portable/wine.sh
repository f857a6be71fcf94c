# Sourced by run_wine.sh and run_port_check.sh: finds Wine and makes a private, console-only
# prefix in $work (once, about 15 s); sets $wine. Without Wine: skipped (exit 77), but in CI
# (CI=true, whose .ci/deps --ci installs wine64) a failure.
wine=$(command -v wine64 || command -v wine || true)
[ -n "$wine" ] || [ ! -x /usr/lib/wine/wine64 ] || wine=/usr/lib/wine/wine64
if [ -z "$wine" ]; then
  [ "${CI:-}" != "true" ] || { echo "FAIL (CI): Wine is not installed (.ci/deps --ci installs wine64)"; exit 1; }
  echo "SKIP: Wine is not installed (apt-get install wine64)"; exit 77
fi
export WINEPREFIX=$work/prefix WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
mkdir -p "$work"
if [ ! -f "$WINEPREFIX/.auv-ready" ]; then
  rm -rf "$WINEPREFIX"
  "$wine" wineboot -i > "$work/wineboot.log" 2>&1 || { cat "$work/wineboot.log"; echo "FAIL: wineboot"; exit 1; }
  touch "$WINEPREFIX/.auv-ready"
fi

# unpack_fmus DIR ID...: each ID.fmu of $fmu_root into DIR/ID, checking both binaries.
unpack_fmus() {
  local dir=$1 id b
  shift
  rm -rf "$dir"
  for id in "$@"; do
    [ -f "$fmu_root/$id.fmu" ] || { echo "FAIL: $fmu_root/$id.fmu not built"; exit 1; }
    mkdir -p "$dir/$id"
    (cd "$dir/$id" && cmake -E tar xf "$fmu_root/$id.fmu")
    for b in "binaries/linux64/$id.so" "binaries/win64/$id.dll"; do
      [ -f "$dir/$id/$b" ] || { echo "FAIL: $id.fmu has no $b"; exit 1; }
    done
  done
}
