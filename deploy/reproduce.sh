#!/usr/bin/env bash
# Regenerates docs/REPRODUCTION.md: the main job (deploy/run-main.sh: the 240 s figure-eight,
# recorded), the wind-tolerance campaign (scenarios/wind-sweep.json), and the report of the
# main run's recording with the campaign's knee, which writes the table; the campaign's table
# and plot are copied to docs/wind-sweep.{md,svg}.
# Takes about 15 minutes on 2 idle cores (the campaign is most of it).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TANDEM_BUILD_DIR:-$repo/build}"
cd "$repo"
./deploy/run-main.sh
"$build/components/app/tandem" campaign scenarios/wind-sweep.json
run_dir=runs/figure-eight-per-component
"$build/components/app/tandem" report "$run_dir/run.mcap" -o "$run_dir/report" \
  --campaign runs/wind-sweep/campaign.json --reproduction docs/REPRODUCTION.md
# The campaign's table and plot beside it (generated too).
cp runs/wind-sweep/campaign.md docs/wind-sweep.md
cp runs/wind-sweep/campaign.svg docs/wind-sweep.svg
echo "reproduce: wrote docs/REPRODUCTION.md, docs/wind-sweep.md, docs/wind-sweep.svg"
