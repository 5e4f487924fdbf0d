#!/usr/bin/env bash
# One real run, two implementations of the same figures: the monitor's summary.json (C++,
# components/monitor) and the report's reading of the run's recording (Node,
# components/report/src/fidelity.mjs) must agree on every figure they share (the d band, the
# velocity tracking per window, the calm load share per rho phase, the wind recovery, the
# payload tracking RMS, the d range, the sample count) within fidelity.mjs's
# AGREEMENT_TOLERANCE (1e-9; counts exactly). `tandem report --summary` does the comparison
# and exits 4 on any disagreement.
# The run: the figure-eight for 90 s in one process on Cyclone DDS (a test domain of its own),
# with the wind moved to 25-40 s and rho to 2/3 at 45 s, so that every window of the summary
# has samples in a short run (the static obstacle's task-1 episode ends near 75 s, so the second
# phase is calm from then on; checked below: the agreement must not be vacuous). Then a
# summary with one figure nudged by 1e-6 must make the report fail, naming the figure.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
acquire_domain
cd "$SRC"
run="$WORK/runs/agree"
"$TANDEM" run --scenario scenarios/figure-eight.json --duration-s 90 --dds cyclonedds --domain "$DOMAIN" \
  --set 'wind.windows=[{"t_start_s": 25, "t_end_s": 40, "v_world_m_s": [5.5, 0, 0]}]' \
  --set 'rho_schedule=[{"t_s": 0, "rho": 0.5}, {"t_s": 45, "rho": 0.6666666666666666}]' \
  --runs-dir "$WORK/runs" --name agree --record "$run/run.mcap" --no-progress --no-digests > "$WORK/run.log" 2>&1 \
  || { tail -20 "$WORK/run.log"; fail "the run failed"; }
[ -s "$run/run.mcap" ] && [ -s "$run/summary.json" ] || fail "the run left no run.mcap or summary.json"
"$TANDEM" report "$run/run.mcap" -o "$WORK/report" --summary "$run/summary.json" --no-png > "$WORK/report.log" 2>&1 \
  || { cat "$WORK/report.log"; fail "the report's figures and summary.json disagree (or the report failed)"; }
# Not vacuous: every compared window has samples.
python3 - "$WORK/report/metrics.json" <<'PY' || fail "a compared figure is empty in this run"
import json, sys
m = json.load(open(sys.argv[1]))
f = m["fidelity"]
empty = []
if f["distance_band"]["fraction_inside"] is None: empty.append("distance_band")
for v, per in f["velocity_tracking_rms"].items():
    empty += [f"{v}.{w}" for w, x in per.items() if x is None]
empty += [f"load_share_calm rho={p['rho']:.3f}" for p in f["load_share_calm"] if p["mean_share_f1"] is None]
if len(f["load_share_calm"]) != 2: empty.append("the two rho phases")
empty += [f"wind_recovery {r['t_wind_stop_s']}" for r in f["wind_recovery"] if r["payload_xy_rms_m"] is None]
if len(f["wind_recovery"]) != 1: empty.append("the wind recovery")
if m["payload_tracking_rms_m"]["after_20_s"] is None: empty.append("payload_tracking_rms_m.after_20_s")
if empty: sys.exit("empty: " + ", ".join(empty))
print(f"compared: {m['monitor_samples']} samples; band {f['distance_band']['samples']}, "
      f"calm share {[p['calm_samples'] for p in f['load_share_calm']]}, recovery {f['wind_recovery'][0]['samples']}")
PY
# The check can fail: one figure moved by 1e-6 (1000 x the tolerance).
python3 - "$run/summary.json" "$WORK/nudged.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["fidelity"]["load_share_calm"][1]["mean_share_f1"] += 1e-6
json.dump(s, open(sys.argv[2], "w"))
PY
rc=0
"$TANDEM" report "$run/run.mcap" -o "$WORK/report2" --summary "$WORK/nudged.json" --no-png > "$WORK/nudged.log" 2>&1 || rc=$?
[ "$rc" = 4 ] || { cat "$WORK/nudged.log"; fail "a nudged summary gave exit $rc, not 4"; }
grep -q "fidelity.load_share_calm.1.mean_share_f1" "$WORK/nudged.log" || { cat "$WORK/nudged.log"; fail "the disagreement does not name the figure"; }
echo "PASS: the report's figures from run.mcap equal summary.json's; a nudged summary is refused"
