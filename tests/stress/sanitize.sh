#!/usr/bin/env bash
# A sanitizer build (its own directory, never the Release one) and the tests it runs
# (docs/robustness.md). Any report fails the test that triggered it (halt_on_error, no recovery).
#
#   tests/stress/sanitize.sh address [--build-dir DIR] [--jobs J] [--tests "bin ..."] [--cmake "-DX=Y ..."] [-- CTEST_ARGS]
#     ASan + UBSan (gcc, -DTANDEM_SANITIZE=address,undefined, both vendors unless --cmake turns
#     them off): the core and component tiers (ctest -L 'core|components', the binaries of the
#     target tests_core_components), unless --tests/CTEST_ARGS narrow it.
#   tests/stress/sanitize.sh address --fuzz-build DIR [--jobs J] [-- CTEST_ARGS]
#     The same tiers built in the fuzz build DIR (tests/fuzz/build_args.sh: clang, ASan + UBSan
#     and libFuzzer's coverage, no vendor), so that after tests/fuzz/run.sh only the tests'
#     own sources are compiled (after ctest -R fuzz.all: --fuzz-build build/fuzz-build).
#   tests/stress/sanitize.sh thread [...]
#     TSan (-DTANDEM_SANITIZE=thread): the executors, the transport on every backend and the
#     recorder core, with the suppressions of tests/stress/tsan.supp (each justified there) and
#     tests/stress/tsan_clocklock.c preloaded (Fast DDS's timed locks, which TSan would not see).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
mode=${1:?usage: sanitize.sh address|thread [--build-dir DIR] [--jobs J] [--tests "bin ..."] [-- CTEST_ARGS]}
shift
jobs=2
build=""
bins=""
extra=()
fuzz_build=0
while (($#)); do
  case "$1" in
    --build-dir) build=$2; shift 2 ;;
    --fuzz-build) build=$2; fuzz_build=1; shift 2 ;;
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
    default_bins="tests_core_components"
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
# The gtest timeouts are for Release builds; under the sanitizers the cable and closed-loop
# simulations run up to ~100 times slower (docs/robustness.md), so they get 5 times as long.
timeout_factor=5
t0=$(date +%s)
mkdir -p "$build"
build=$(cd "$build" && pwd)
if ((fuzz_build)); then
  [ "$mode" = address ] || { echo "sanitize.sh: --fuzz-build is an ASan + UBSan build" >&2; exit 2; }
  # shellcheck source=../fuzz/build_args.sh
  . "$src/tests/fuzz/build_args.sh"
  cmake -S "$src" -B "$build" "${fuzz_cmake_args[@]}" -DTANDEM_TEST_TIMEOUT_FACTOR=$timeout_factor >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
else
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # -O1 with debug lines, assertions kept; the benchmarks are not built.
  cmake -S "$src" -B "$build" -DTANDEM_SANITIZE="$flags" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DTANDEM_BUILD_BENCHMARKS=OFF \
    -DTANDEM_TEST_TIMEOUT_FACTOR=$timeout_factor "${launcher[@]}" "${extra[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
fi
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target $bins >"$build/build.log" 2>&1 || { tail -40 "$build/build.log"; exit 1; }
t1=$(date +%s)
echo "sanitize ($flags): build $((t1 - t0)) s"
cd "$build"
if ((${#ctest_args[@]} == 0)); then
  # Every ctest entry of the binaries built: their gtest suites.
  suites=$(for b in $bins; do f=$(find "$build" -type f -name "$b" -perm -u+x | head -1); "$f" --gtest_list_tests | sed -n 's/^\([A-Za-z0-9_/]*\)\..*/\1/p'; done | sort -u | paste -sd'|')
  ctest_args=(-R "^($suites)\\.")
fi
# Every report also goes to a file of reports/ (<tool>.<pid>), so that one made in a child
# process whose exit status a test does not look at still fails the run.
reports="$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# ASan + UBSan tests run $jobs at a time (like the default set); TSan's are slowed 5-15 times,
# so one at a time, as their leases and deadlines were set for.
if [ "$mode" = address ]; then
  ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan"
  UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$reports/ubsan"
  test_jobs=$jobs
else
  TSAN_OPTIONS="$TSAN_OPTIONS:log_path=$reports/tsan"
  test_jobs=1
  # The locks Fast DDS takes with pthread_mutex_clocklock, made visible to TSan (the file says why).
  cc -O2 -shared -fPIC -o "$build/libtsan_clocklock.so" "$here/tsan_clocklock.c"
  export LD_PRELOAD="$build/libtsan_clocklock.so${LD_PRELOAD:+:$LD_PRELOAD}"
fi
rc=0
ctest "${ctest_args[@]}" --output-on-failure -j"$test_jobs" >"$build/ctest.log" 2>&1 || rc=$?
grep -E "tests passed|tests failed|Total Test time" "$build/ctest.log" || true
if [ -n "$(ls -A "$reports")" ]; then
  echo "sanitize ($flags): reports in $reports:"
  grep -hE "ERROR: AddressSanitizer|runtime error:|WARNING: ThreadSanitizer|ERROR: LeakSanitizer|SUMMARY: " "$reports"/* | sort | uniq -c | head -40
  first=$(find "$reports" -type f -printf "%f\n" | sort | head -1)
  echo "---- the first, $reports/$first:"
  head -80 "$reports/$first"
  rc=1
else
  echo "sanitize ($flags): no sanitizer report"
fi
echo "sanitize ($flags): tests $(($(date +%s) - t1)) s; log $build/ctest.log"
exit $rc
