#!/usr/bin/env bash
# bench_recorder.sh [SECONDS] [DDS]: the recorder's cost. Runs figure-eight.json in lock-step,
# one process per component on DDS (default cyclonedds), SECONDS simulated (default 240),
# without and then with --record, one after the other, and prints the wall times, the
# slowdown, the file size and messages per second, with the machine and its load. A benchmark,
# not a test: nothing is asserted.
set -euo pipefail
seconds="${1:-240}" dds="${2:-cyclonedds}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tandem="${TANDEM:-${TANDEM_BUILD_DIR:-$repo/build}/components/app/tandem}"
work="$(mktemp -d /tmp/tandem-bench-rec.XXXXXX)"
trap 'rm -rf "$work"' EXIT
source "$repo/tests/support/test_domain.sh"  # a domain no concurrent test or benchmark uses
acquire_domain
domain="$DOMAIN"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cpus; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
run() {
  local name="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$tandem" launch "$repo/deploy/per-component.json" --scenario "$repo/scenarios/figure-eight.json" --dds "$dds" \
    --domain "$domain" --duration-s "$seconds" --runs-dir "$work" --name "$name" --no-progress "$@" >"$work/$name.txt" 2>&1 ||
    { cat "$work/$name.txt"; echo "bench: run $name failed" >&2; exit 1; }
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
plain=$(run plain)
echo "without recorder: ${plain} s wall for ${seconds} s simulated (load now $(cut -d' ' -f1 /proc/loadavg))"
recorded=$(run recorded --record)
echo "with recorder:    ${recorded} s wall (load now $(cut -d' ' -f1 /proc/loadavg))"
file="$work/recorded/run.mcap"
size=$(stat -c %s "$file")
msgs=$(sed -n 's/.*bytes, \([0-9]*\) messages$/\1/p' "$work/recorded.txt" | tail -1)
awk -v s="$size" -v m="$msgs" -v r="$recorded" -v p="$plain" -v sim="$seconds" 'BEGIN {
  printf "file: %d bytes (%.1f MiB), %d messages\n", s, s / 1048576, m
  printf "messages per wall second: %.0f; per simulated second: %.0f\n", m / r, m / sim
  printf "slowdown: %.1f %%\n", (r / p - 1) * 100 }'
"$tandem" info "$file" | sed -n '/^chunks/p'
