#!/usr/bin/env bash
# find_package.sh: an outside C++ application against the installed tandem alone.
#   1. `cmake --install` into a temporary prefix.
#   2. With the source and build trees hidden (tests/install/hide_checkout.sh) and from a
#      directory outside both, an outside CMake project configures with CMAKE_PREFIX_PATH=<prefix>
#      only and builds:
#      - copies of examples/obstacle_source and examples/state_reader (each example's own sources
#        and CMakeLists.txt with its find_package(tandem CONFIG), as subdirectories; nothing else
#        of tandem);
#      - every installed header of include/tandem/{msg,transport} in one translation unit linked
#        to tandem::transport, and each vendor's types header linked to tandem::types_<vendor>;
#        the programs then run. A header that includes anything not installed fails.
#      The compiler cache, if any, keys on paths relative to the test's directory (a cached
#      object still needs every header it was made from, at the same place).
#   3. On each vendor, the installed tandem runs scenarios/figure-eight-external.json
#      asynchronously (external source 7 declared) while the example publishes a track of
#      source 7 moving towards the formation on the same vendor; the run's summary must name a
#      detection of source 7. Without the example's samples no track of source 7 exists.
#      Meanwhile two state_readers read tandem/vehicle_state: the one in the partitions tandem's
#      readers use ("", "vehicle-*") must get samples from both vehicles' writers, the one in the
#      default partition only none (vehicle i writes in "vehicle-<i>").
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
BUILD="${TANDEM_BINARY_DIR:?set by ctest}"
CMAKE="${CMAKE_COMMAND:?set by ctest}"
read -r -a vendors <<<"${TANDEM_VENDORS:?set by ctest: the compiled-in DDS vendors}"
prefix="$WORK/prefix" cwd="$WORK/cwd"
mkdir -p "$cwd"
ms_since() { echo $((($(date +%s%N) - $1) / 1000000)); }

"$CMAKE" --install "$BUILD" --prefix "$prefix" >"$WORK/install.log" 2>&1 || { tail -20 "$WORK/install.log"; fail "cmake --install failed"; }
[ -f "$prefix/lib/cmake/tandem/tandemConfig.cmake" ] || fail "no lib/cmake/tandem/tandemConfig.cmake in the prefix"
cp -r "$SRC/examples/obstacle_source" "$cwd/example-src"
cp -r "$SRC/examples/state_reader" "$cwd/reader-src"

# The check project: every installed API header, then each vendor's types.
check="$cwd/check-src"
mkdir -p "$check"
(cd "$prefix/include" && find tandem/msg tandem/transport -name '*.hpp' | sort | sed 's|.*|#include "&"|') >"$check/all_headers.cpp"
[ "$(wc -l <"$check/all_headers.cpp")" -ge 10 ] || fail "the prefix holds only $(wc -l <"$check/all_headers.cpp") API headers"
echo 'int main() { return tandem::transport::available_vendors().empty() ? 1 : 0; }' >>"$check/all_headers.cpp"
{
  echo 'cmake_minimum_required(VERSION 3.22)'
  echo 'project(tandem_installed_check LANGUAGES C CXX)'
  echo 'find_package(tandem CONFIG REQUIRED COMPONENTS transport msgs)'
  echo 'add_subdirectory(../example-src example)'
  echo 'add_subdirectory(../reader-src state_reader)'
  echo 'add_executable(all_headers all_headers.cpp)'
  echo 'target_link_libraries(all_headers PRIVATE tandem::transport)'
} >"$check/CMakeLists.txt"
for dds in "${vendors[@]}"; do
  case "$dds" in
    fastdds)
      printf '%s\n' '#include "tandem_msgsPubSubTypes.h"' \
        'int main() { tandem::msg::ObstacleTrackSetPubSubType t; tandem::msg::ObstacleTrackSet s; return t.getSerializedSizeProvider(&s)() > 0 ? 0 : 1; }' \
        >"$check/types_fastdds.cpp"
      printf '%s\n' 'add_executable(types_fastdds types_fastdds.cpp)' \
        'target_link_libraries(types_fastdds PRIVATE tandem::types_fastdds)' >>"$check/CMakeLists.txt" ;;
    cyclonedds)
      printf '%s\n' '#include "tandem_msgs.h"' \
        'int main(void) { return tandem_msg_ObstacleTrackSet_desc.m_size > 0 ? 0 : 1; }' >"$check/types_cyclonedds.c"
      printf '%s\n' 'add_executable(types_cyclonedds types_cyclonedds.c)' \
        'target_link_libraries(types_cyclonedds PRIVATE tandem::types_cyclonedds)' >>"$check/CMakeLists.txt" ;;
  esac
done

source "$(dirname "${BASH_SOURCE[0]}")/hide_checkout.sh"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
export CCACHE_BASEDIR="$WORK"
start_ns=$(date +%s%N)
isolated "$CMAKE" -S check-src -B check-build -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  "${launcher[@]}" >"$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; fail "cmake configure against the prefix failed"; }
configure_ms=$(ms_since "$start_ns")
isolated "$CMAKE" --build check-build -j2 >"$WORK/build.log" 2>&1 ||
  { tail -40 "$WORK/build.log"; fail "the build against the prefix failed"; }
echo "outside project: configured in $configure_ms ms, built in $(($(ms_since "$start_ns") - configure_ms)) ms against $prefix"
# The link closure: every check program runs.
for exe in "$cwd"/check-build/all_headers "$cwd"/check-build/types_*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  isolated "$exe" || fail "$(basename "$exe") (built against the prefix) failed"
done
ls "$cwd"/check-build/types_* >/dev/null 2>&1 || fail "no types_<vendor> check was built"

acquire_domain
tandem="$prefix/bin/tandem" example="$cwd/check-build/example/obstacle_source" reader="$cwd/check-build/state_reader/state_reader"
for dds in "${vendors[@]}"; do
  # The track starts 6.1 m from the formation centre's start, outside the range where task 1's
  # potential exceeds varsigma (3.7 m), and moves towards it at 1 m/s: it comes into range after
  # about 2.4 s however the formation flies, when the monitor has had its track for seconds (a
  # detection names the track nearest the formation at its first active sample).
  isolated "$example" "$dds" "$DOMAIN" 7 9 6 8 1 0 -1 0 >"$WORK/example-$dds.txt" 2>&1 &
  example_pid=$!
  isolated "$reader" "$dds" "$DOMAIN" 6 >"$WORK/reader-$dds.txt" 2>&1 &
  reader_pid=$!
  isolated "$reader" "$dds" "$DOMAIN" 6 default-partition >"$WORK/reader-default-$dds.txt" 2>&1 &
  reader_default_pid=$!
  PIDS+=("$example_pid" "$reader_pid" "$reader_default_pid")
  isolated "$tandem" run --scenario "$prefix/share/tandem/scenarios/figure-eight-external.json" --dds "$dds" --mode async \
    --rtf 1 --domain "$DOMAIN" --duration-s 7 --runs-dir runs --name "ext-$dds" --no-progress >"$WORK/run-$dds.log" 2>&1 ||
    { tail -20 "$WORK/run-$dds.log"; fail "$dds: the installed tandem's async run failed"; }
  wait "$example_pid" || { cat "$WORK/example-$dds.txt"; fail "$dds: the example failed"; }
  wait "$reader_pid" || { cat "$WORK/reader-$dds.txt"; fail "$dds: the state reader failed"; }
  wait "$reader_default_pid" || { cat "$WORK/reader-default-$dds.txt"; fail "$dds: the default-partition state reader failed"; }
  cat "$WORK/example-$dds.txt" "$WORK/reader-$dds.txt" "$WORK/reader-default-$dds.txt"
  grep -Eq '^state-reader \("", vehicle-\*\): [1-9][0-9]* samples from 2 writers$' "$WORK/reader-$dds.txt" ||
    fail "$dds: the reader in the vehicle partitions did not get both vehicles' states"
  grep -q '^state-reader (default partition): 0 samples from 0 writers$' "$WORK/reader-default-$dds.txt" ||
    fail "$dds: the reader in the default partition saw vehicle states"
  python3 - "$cwd/runs/ext-$dds/summary.json" "$dds" <<'PY' || fail "$dds: check"
import json, sys
s = json.load(open(sys.argv[1]))
det = [d for d in s["obstacle_detections"] if d["source_id"] == 7]
assert det, f"{sys.argv[2]}: no detection of source 7 (the example's): {s['obstacle_detections']}"
print(f"{sys.argv[2]}: detection of source 7 at t = {det[0]['t_s']:.2f} s, {det[0]['distance_m']:.2f} m from the formation centre")
PY
done
echo "PASS"
