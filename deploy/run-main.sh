#!/usr/bin/env bash
# The README's run command: install, build, and launch figure-eight.json in lock-step with one
# process per component on the default vendor; prints the run's summary. The run is recorded
# to runs/<name>/run.mcap (size and message count printed at the end); --no-record turns it off.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/build.sh"
build="${TANDEM_BUILD_DIR:-$repo/build}"
cd "$repo"
args=() record=(--record)
for a in "$@"; do
  if [ "$a" = "--no-record" ]; then record=(); else args+=("$a"); fi
done
exec "$build/components/app/tandem" launch deploy/per-component.json --scenario scenarios/figure-eight.json \
  "${record[@]}" "${args[@]}"
