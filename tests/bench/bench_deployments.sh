#!/usr/bin/env bash
# bench_deployments.sh [SECONDS] [TANDEM]: the real-time factor of figure-eight.json in every
# placement and vendor, measured one after the other in this run, with each ratio to the
# in-process run (local transport). Lock-step, so every row computes the same numbers (the
# final digests are printed to show it); only the transport and the process layout differ.
# Not a test: speed is measured here, never asserted. Prints the machine it ran on.
#   SECONDS: simulated seconds per run (default 20). TANDEM: the executable (default
#   build/components/app/tandem). DOMAIN: the DDS domain (default 90).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-20}"
tandem="${2:-$repo/build/components/app/tandem}"
domain="${DOMAIN:-90}"
[ -x "$tandem" ] || { echo "bench_deployments: no executable at $tandem (build first: ./deploy/build.sh)" >&2; exit 2; }
work="$(mktemp -d /tmp/tandem-bench.XXXXXX)"
trap 'rm -rf "$work"' EXIT

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores, $(uname -sr)"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "figure-eight.json, ${seconds} s simulated per row, lock-step"
echo

# name | how (run/launch) | deployment | vendor | extra --set
rows=(
  "in-process (local)|run|single-process.json|local|"
  "one process, Cyclone DDS|run|single-process.json|cyclonedds|"
  "one process, Fast DDS|run|single-process.json|fastdds|"
  "per component, Cyclone DDS|launch|per-component.json|cyclonedds|"
  "per component, Fast DDS|launch|per-component.json|fastdds|"
  "mixed vendors (helicopters on Fast DDS)|launch|mixed-vendor.json|cyclonedds|"
  "mixed vendors, Gauss-Seidel coupling|launch|mixed-vendor.json|cyclonedds|lockstep.coupling=gauss_seidel"
  "kinematic vehicles, in-process|run|kinematic-single-process.json|local|"
)

printf '%-42s %10s %10s %14s  %s\n' "placement" "RTF" "wall s" "RTF / local" "final digest"
ref_rtf=""
for row in "${rows[@]}"; do
  IFS='|' read -r name how deploy vendor set <<<"$row"
  args=(--scenario "$repo/scenarios/figure-eight.json" --dds "$vendor" --domain "$domain" --duration-s "$seconds"
        --runs-dir "$work" --name run --no-progress --no-digests)
  [ -n "$set" ] && args+=(--set "$set")
  if [ "$how" = run ]; then
    cmd=("$tandem" run --deploy "$repo/deploy/$deploy" "${args[@]}")
  else
    cmd=("$tandem" launch "$repo/deploy/$deploy" "${args[@]}")
  fi
  if ! "${cmd[@]}" >"$work/out.txt" 2>&1; then
    printf '%-42s %s\n' "$name" "FAILED: $(grep -v "^\s*$" "$work/out.txt" | tail -n 1)"
    continue
  fi
  read -r rtf wall digest < <(python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
print(s["real_time_factor"], s["wall_s"], s["final_digest"])' "$work/run/summary.json")
  [ -z "$ref_rtf" ] && ref_rtf="$rtf"
  ratio=$(python3 -c "print(f'{float(\"$rtf\") / float(\"$ref_rtf\"):.3f}')")
  printf '%-42s %10.2f %10.1f %14s  %s\n' "$name" "$rtf" "$wall" "$ratio" "$digest"
done
echo
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
