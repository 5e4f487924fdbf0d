#!/usr/bin/env bash
# Campaign throughput, local engine against Slurm (a single-node cluster started here, as in
# tests/campaign/slurm_cluster.sh): one campaign of POINTS points of DURATION_S s each (the
# figure-eight with a constant wind, in-process local transport), run by
# `tandem campaign --executor local --workers 2` and by `--executor slurm` (2 CPUs: 2 tasks at
# once), from submission to the collect job's end. Prints runs per hour of each and what the
# Slurm path adds per run; the two campaign.json must be equal. Usage (from the build tree):
#   TANDEM=build/components/app/tandem TANDEM_SOURCE_DIR=. tests/bench/bench_campaign_engines.sh [POINTS] [DURATION_S]
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/../campaign/slurm_lib.sh"
POINTS=${1:-12}
DURATION_S=${2:-30}
cd "$WORK"
start_slurm_cluster
python3 - "$SRC" "$WORK/bench.json" "$POINTS" "$DURATION_S" <<'PY'
import json, sys
src, out, n, d = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
json.dump({"name": "bench", "scenario": f"{src}/scenarios/figure-eight.json", "deploy": f"{src}/deploy/single-process.json",
           "duration_s": d, "workers": 2, "run_timeout_s": 3600,
           "parameters": [{"name": "wind_km_h", "linspace": [0, 30, n]}],
           "set": {"wind.windows": [], "wind.constant_v_world_m_s": ["=wind_km_h * (1000 / 3600)", 0.0, 0.0]},
           "measures": [{"name": "d_max_m", "summary": "distance_d_m.whole_run.max"}]}, open(out, "w"))
PY
t0=$(date +%s.%N)
"$TANDEM" campaign bench.json --out "$WORK/local" --workers 2 --no-progress > local.txt 2>&1 || { cat local.txt; fail "local"; }
t1=$(date +%s.%N)
"$TANDEM" campaign bench.json --executor slurm --out "$WORK/slurm" > submit.txt 2>&1 || { cat submit.txt; fail "submit"; }
read -r AJ CJ <<<"$(sed -n 's/^submitted array job \([0-9]*\) and collect job \([0-9]*\).*/\1 \2/p' submit.txt)"
wait_jobs 7200 "$AJ" "$CJ"
t2=$(date +%s.%N)
cmp "$WORK/local/campaign.json" "$WORK/slurm/campaign.json" || fail "the engines' campaign.json differ"
python3 - "$WORK" "$POINTS" "$DURATION_S" "$t0" "$t1" "$t2" <<'PY'
import glob, json, sys
work, n, d = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
t0, t1, t2 = map(float, sys.argv[4:])
def run_wall(engine):
    w = [json.load(open(f))["wall_s"] for f in glob.glob(f"{work}/{engine}/points/*/timing.json")]
    return sum(w) / len(w)
loc, slu = t1 - t0, t2 - t1
print(f"{n} points x {d:g} s, 2 at a time: local {loc:.1f} s = {n * 3600 / loc:.0f} runs/h; "
      f"slurm {slu:.1f} s (submission to the collect job's end) = {n * 3600 / slu:.0f} runs/h")
print(f"mean run wall time inside run-point: local {run_wall('local'):.2f} s, slurm {run_wall('slurm'):.2f} s; "
      f"the Slurm path adds {(slu - loc) * 2 / n:.2f} s per run (per CPU slot), {slu - loc:.1f} s in all")
PY
