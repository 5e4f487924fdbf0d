#!/usr/bin/env bash
# Installs the dependencies (apt-get), configures and builds tandem into build/.
# Used by deploy/run-main.sh and deploy/run-tests.sh; extra arguments go to cmake configure.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/install-deps.sh"
build="${TANDEM_BUILD_DIR:-$repo/build}"
jobs="${TANDEM_JOBS:-$(nproc)}"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$jobs"
# The report program's npm packages (components/report/package-lock.json), once per lock file.
report="$repo/components/report"
if [ ! -f "$report/node_modules/.package-lock.json" ] || [ "$report/package-lock.json" -nt "$report/node_modules/.package-lock.json" ]; then
  (cd "$report" && npm ci --no-audit --no-fund --loglevel=error)
fi
