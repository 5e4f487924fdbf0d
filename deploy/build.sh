#!/usr/bin/env bash
# Installs the dependencies (apt-get), configures and builds tandem into build/
# (TANDEM_BUILD_DIR overrides), and installs the report program's npm packages.
#   build.sh [--target NAME]... [CMAKE_CONFIGURE_ARGS...]
# --target: build only these targets (deploy/run-main.sh builds only `tandem`); default: all,
# every test included (deploy/run-tests.sh). Other arguments go to cmake configure.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
targets=() configure=()
while (($#)); do
  case "$1" in
    --target) targets+=(--target "$2"); shift ;;
    *) configure+=("$1") ;;
  esac
  shift
done
"$repo/deploy/install-deps.sh"
build="${TANDEM_BUILD_DIR:-$repo/build}"
jobs="${TANDEM_JOBS:-$(nproc)}"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release "${configure[@]}" >/dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
# The report program's npm packages (components/report/package-lock.json), once per lock file.
report="$repo/components/report"
if [ ! -f "$report/node_modules/.package-lock.json" ] || [ "$report/package-lock.json" -nt "$report/node_modules/.package-lock.json" ]; then
  (cd "$report" && npm ci --no-audit --no-fund --loglevel=error)
fi
# tandem view's live page: three.js (components/view/page/package-lock.json), served from there.
page="$repo/components/view/page"
if [ ! -f "$page/node_modules/.package-lock.json" ] || [ "$page/package-lock.json" -nt "$page/node_modules/.package-lock.json" ]; then
  (cd "$page" && npm ci --no-audit --no-fund --loglevel=error)
fi
