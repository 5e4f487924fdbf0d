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
