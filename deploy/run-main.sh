#!/usr/bin/env bash
# The README's run command: install, build, and launch figure-eight.json in lock-step with one
# process per component on the default vendor; prints the run's summary.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/build.sh"
build="${TANDEM_BUILD_DIR:-$repo/build}"
cd "$repo"
exec "$build/components/app/tandem" launch deploy/per-component.json --scenario scenarios/figure-eight.json "$@"
