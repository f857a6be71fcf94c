#!/bin/sh
# Runs one libFuzzer target for N executions (one process, nice 10) on a working copy of
# its seed corpus plus the regression inputs; new interesting inputs stay in the build
# folder, crashes land in <build>/fuzz/artifacts/TARGET/ and fail the run.
#   tests/fuzz/run_fuzz.sh TARGET N [extra libFuzzer flags...]
# TARGET: coeffset zip md csv fmustate. The clang build folder is $AUV_FUZZ_BUILD
# (default: build-fuzz beside the source), configured and built here when needed.
set -eu
if [ $# -lt 2 ]; then
    echo "usage: $0 TARGET N [libFuzzer flags...]" >&2
    exit 2
fi
target=$1
runs=$2
shift 2
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${AUV_FUZZ_BUILD:-$src/build-fuzz}
cc=${AUV_FUZZ_CC:-clang-14}
case $target in
    coeffset|zip|md|csv|fmustate) ;;
    *) echo "$0: unknown target '$target' (coeffset zip md csv fmustate)" >&2; exit 2 ;;
esac
if [ ! -f "$build/CMakeCache.txt" ]; then
    CC=$cc cmake -S "$src" -B "$build" -DAUV_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build "$build" --target "fuzz_$target" -j2 >/dev/null
work=$build/fuzz/work/$target
artifacts=$build/fuzz/artifacts/$target
mkdir -p "$work" "$artifacts"
seeds=$src/tests/fuzz/corpus/$target
regressions=$src/tests/fuzz/regressions/$target
set -- "$@" "$work" "$seeds"
[ -d "$regressions" ] && set -- "$@" "$regressions"
dict=$src/tests/fuzz/dict/$target.dict
[ -f "$dict" ] && set -- -dict="$dict" "$@"
# tmpfs for the scratch files of the zip and csv targets, when there is one
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then
    TMPDIR=/dev/shm
    export TMPDIR
fi
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS UBSAN_OPTIONS
exec nice -n 10 "$build/fuzz/fuzz_$target" -runs="$runs" -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$@"
