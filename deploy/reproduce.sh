#!/usr/bin/env bash
# Regenerates docs/REPRODUCTION.md and docs/wind-sweep.{md,svg}:
#   1. the main job (deploy/run-main.sh: the 240 s figure-eight, one process per component on
#      the default vendor, recorded to runs/figure-eight-per-component/run.mcap);
#   2. the wind-tolerance campaign (scenarios/wind-sweep.json);
#   3. the same figure-eight with ideal (kinematic) vehicles in one process (the wind recovery's
#      yardstick);
#   4. the report of the main run's recording, checked against its summary.json, with the
#      campaign's knee and the kinematic run, which writes the table.
# The main run's own build is deploy/run-main.sh's (tandem only).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TANDEM_BUILD_DIR:-$repo/build}"
tandem="$build/components/app/tandem"
cd "$repo"
./deploy/run-main.sh
# A fresh campaign: an earlier one's points (of other code) must not be taken over as results.
rm -rf runs/wind-sweep
"$tandem" campaign scenarios/wind-sweep.json
"$tandem" run --scenario scenarios/figure-eight.json --deploy deploy/kinematic-single-process.json --dds local \
  --name figure-eight-kinematic --no-progress --no-digests > /dev/null
run_dir=runs/figure-eight-per-component
"$tandem" report "$run_dir/run.mcap" -o "$run_dir/report" --summary "$run_dir/summary.json" \
  --campaign runs/wind-sweep/campaign.json --kinematic runs/figure-eight-kinematic/summary.json \
  --reproduction docs/REPRODUCTION.md
# The campaign's table and plot beside it (generated too).
cp runs/wind-sweep/campaign.md docs/wind-sweep.md
cp runs/wind-sweep/campaign.svg docs/wind-sweep.svg
echo "reproduce: wrote docs/REPRODUCTION.md, docs/wind-sweep.md, docs/wind-sweep.svg"
