#!/usr/bin/env bash
# A sanitizer build (its own directory, never the Release one) and the tests it runs
# (docs/robustness.md). Any report fails the test that triggered it (halt_on_error, no recovery).
#
#   tests/stress/sanitize.sh address [--build-dir DIR] [--jobs J] [--tests "bin ..."] [--cmake "-DX=Y ..."] [-- CTEST_ARGS]
#     ASan + UBSan (-DTANDEM_SANITIZE=address,undefined): the core and component tiers
#     (ctest -L 'core|components'), unless --tests/CTEST_ARGS narrow it.
#   tests/stress/sanitize.sh thread [...]
#     TSan (-DTANDEM_SANITIZE=thread): the executors, the transport on every backend and the
#     recorder core, with the suppressions of tests/stress/tsan.supp (each justified there).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
mode=${1:?usage: sanitize.sh address|thread [--build-dir DIR] [--jobs J] [--tests "bin ..."] [-- CTEST_ARGS]}
shift
jobs=2
build=""
bins=""
extra=()
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --tests) bins=$2; shift 2 ;;
    --cmake) read -r -a extra <<<"$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "sanitize.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
case "$mode" in
  address)
    flags="address,undefined"
    build=${build:-$src/build-asan}
    default_bins="test_helicopter_core test_cable_core test_controller_core test_controller_closed_loop test_kinematic_core
                  test_recorder_core mcap_golden_writer test_executors test_components"
    ctest_args=(-L 'core|components')
    export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    ;;
  thread)
    flags="thread"
    build=${build:-$src/build-tsan}
    default_bins="test_executors transport_local_backend_test transport_conformance_test transport_raw_sample_test test_recorder_core"
    ctest_args=()  # the tests of the binaries built (below)
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tsan.supp"
    ;;
  *) echo "sanitize.sh: mode is address or thread" >&2; exit 2 ;;
esac
# --tests without CTEST_ARGS: the tests of those binaries (their gtest suites, below).
[ -n "$bins" ] && ctest_args=()
bins=${bins:-$default_bins}
(($#)) && ctest_args=("$@")
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
t0=$(date +%s)
mkdir -p "$build"
# -O1 with debug lines, assertions kept; the benchmarks are not built.
cmake -S "$src" -B "$build" -DTANDEM_SANITIZE="$flags" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DTANDEM_BUILD_BENCHMARKS=OFF \
  "${launcher[@]}" "${extra[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target $bins >"$build/build.log" 2>&1 || { tail -40 "$build/build.log"; exit 1; }
t1=$(date +%s)
echo "sanitize ($flags): build $((t1 - t0)) s"
cd "$build"
if ((${#ctest_args[@]} == 0)); then
  # Every ctest entry of the binaries built: their gtest suites.
  suites=$(for b in $bins; do f=$(find "$build/tests" -type f -name "$b" -perm -u+x | head -1); "$f" --gtest_list_tests | sed -n 's/^\([A-Za-z0-9_/]*\)\..*/\1/p'; done | sort -u | paste -sd'|')
  ctest_args=(-R "^($suites)\\.")
fi
rc=0
ctest "${ctest_args[@]}" --output-on-failure -j1 >"$build/ctest.log" 2>&1 || rc=$?
grep -E "tests passed|tests failed|Total Test time" "$build/ctest.log" || true
grep -E "ERROR: AddressSanitizer|runtime error:|WARNING: ThreadSanitizer|ERROR: LeakSanitizer|SUMMARY: " "$build/ctest.log" | sort | uniq -c | head -40 || true
echo "sanitize ($flags): tests $(($(date +%s) - t1)) s; log $build/ctest.log"
exit $rc
