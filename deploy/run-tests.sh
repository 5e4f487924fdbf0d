#!/usr/bin/env bash
# The README's test command: install, build, and run the default test set (everything but
# the long "soak" runs) on both DDS vendors for real.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/build.sh"
build="${TANDEM_BUILD_DIR:-$repo/build}"
# The MCAP validation tests read recordings with the official npm libraries (tests/mcap,
# pinned by its package-lock.json).
if command -v npm >/dev/null; then (cd "$repo/tests/mcap" && npm ci --no-audit --no-fund --loglevel=error); fi
if command -v npm >/dev/null; then (cd "$repo/tests/ros2" && npm ci --no-audit --no-fund --loglevel=error); fi  # ROS 2 checks
# The view tests' clients: Foxglove's WebSocket client and decoders (tests/view/package-lock.json).
if command -v npm >/dev/null; then (cd "$repo/tests/view" && npm ci --no-audit --no-fund --loglevel=error); fi
cd "$build"
start=$(date +%s)
ctest --output-on-failure -j "${TANDEM_TEST_JOBS:-2}" -LE soak "$@"
echo "tests: wall time $(( $(date +%s) - start )) s"
