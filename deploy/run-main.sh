#!/usr/bin/env bash
# The README's run command: install, build the tandem executable (no tests), and launch
# figure-eight.json in lock-step with one process per component on the default vendor,
# recorded to runs/<name>/run.mcap. The run ends with its human summary (the full figures are
# in runs/<name>/summary.json); then the report of its recording is written (tandem report,
# checked against the summary) and the page to open is printed.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/build.sh" --target tandem
build="${TANDEM_BUILD_DIR:-$repo/build}"
cd "$repo"
args=() record=(--record)
for a in "$@"; do
  if [ "$a" = "--no-record" ]; then record=(); else args+=("$a"); fi
done
"$build/components/app/tandem" launch deploy/per-component.json --scenario scenarios/figure-eight.json \
  "${record[@]}" "${args[@]}"
# The run's directory: runs/<name>/, unless --runs-dir or --name say otherwise.
runs_dir=runs name=figure-eight-per-component
set -- "${args[@]}"
while (($#)); do
  case "$1" in
    --runs-dir) runs_dir="$2"; shift ;;
    --name) name="$2"; shift ;;
  esac
  shift
done
run_dir="$runs_dir/$name"
if ((${#record[@]} == 0)); then
  echo "run-main: --no-record, so no report" >&2
elif [ -f "$run_dir/run.mcap" ]; then
  # --summary: the report's figures must equal the monitor's summary.json of the same run.
  "$build/components/app/tandem" report "$run_dir/run.mcap" -o "$run_dir/report" --summary "$run_dir/summary.json"
else
  echo "run-main: no recording $run_dir/run.mcap, so no report" >&2
fi
