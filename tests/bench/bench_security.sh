#!/usr/bin/env bash
# bench_security.sh [SECONDS] [TANDEM]: how much DDS Security (authentication, access control,
# everything encrypted) slows a lock-step run. For each placement the unsecured and the secured
# run are measured back to back in this run, and the ratio is printed; the final digests show
# that both computed the same numbers. "RTF" is the run's own real-time factor (stepping only);
# "total s" is the wall time of the whole command, start-up (handshakes) included.
# Not a test: speed is measured here, never asserted. Prints the machine and its load.
# One process on Fast DDS compares two delivery paths: unsecured through loopback, secured
# in-process (knob secured_intraprocess_delivery, qos/vendor/fastdds.json).
#   SECONDS: simulated seconds per run (default 10). DOMAIN: the DDS domain (default: the
#   first free one, by the tests' domain locks).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-10}"
tandem="${2:-$repo/build/components/app/tandem}"
if [ -n "${DOMAIN:-}" ]; then
  domain="$DOMAIN"
else
  source "$repo/tests/support/test_domain.sh"  # a domain no concurrent test or benchmark uses
  acquire_domain
  domain="$DOMAIN"
fi
[ -x "$tandem" ] || { echo "bench_security: no executable at $tandem (build first: ./deploy/build.sh)" >&2; exit 2; }
work="$(mktemp -d /tmp/tandem-bench-sec.XXXXXX)"
trap 'rm -rf "$work"' EXIT

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores, $(uname -sr)"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "figure-eight.json, ${seconds} s simulated per run, lock-step"
echo

# name | how (run/launch) | deployment (relative to the repository) | vendor
rows=(
  "one process, Cyclone DDS|run|deploy/single-process.json|cyclonedds"
  "one process, Fast DDS|run|deploy/single-process.json|fastdds"
  "per component, Cyclone DDS|launch|deploy/per-component.json|cyclonedds"
  "two processes, Fast DDS|launch|tests/security/two-process-fastdds.json|fastdds"
  "two processes, mixed vendors|launch|tests/security/two-process-mixed.json|cyclonedds"
)

printf '%-32s %-9s %8s %9s %8s  %s\n' "placement" "security" "RTF" "total s" "ratio" "final digest"
for row in "${rows[@]}"; do
  IFS='|' read -r name how deploy vendor <<<"$row"
  pki="$work/pki-$(basename "$deploy" .json)"
  "$tandem" security init "$pki" --deploy "$repo/$deploy" >/dev/null
  base_rtf="" base_total=""
  for secured in off on; do
    args=(--scenario "$repo/scenarios/figure-eight.json" --dds "$vendor" --domain "$domain" --duration-s "$seconds"
          --runs-dir "$work" --name run --no-progress --no-digests)
    [ "$secured" = on ] && args+=(--secure "$pki")
    if [ "$how" = run ]; then cmd=("$tandem" run --deploy "$repo/$deploy" "${args[@]}"); else cmd=("$tandem" launch "$repo/$deploy" "${args[@]}"); fi
    t0=$(date +%s.%N)
    if ! "${cmd[@]}" >"$work/out.txt" 2>&1; then
      printf '%-32s %-9s %s\n' "$name" "$secured" "FAILED: $(grep -v "^\s*$" "$work/out.txt" | tail -n 1 | cut -c1-120)"
      continue
    fi
    total=$(python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
    read -r rtf digest < <(python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
print(s["real_time_factor"], s["final_digest"])' "$work/run/summary.json")
    if [ "$secured" = off ]; then
      base_rtf="$rtf" base_total="$total" ratio="1"
    else
      ratio=$(python3 -c "print(f'RTF x{float(\"$rtf\") / float(\"$base_rtf\"):.2f}, total x{float(\"$total\") / float(\"$base_total\"):.2f}')")
    fi
    printf '%-32s %-9s %8.2f %9s %8s  %s\n' "$name" "$secured" "$rtf" "$total" "$ratio" "$digest"
  done
done
echo
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
