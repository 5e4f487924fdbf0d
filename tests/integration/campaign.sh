#!/usr/bin/env bash
# tandem campaign on a small plan (figure-eight, 22 s: the RMS is taken after 20 s; two wind levels, two masses, two workers,
# local transport): every run's row, the knee lines, the SVG and the JSON; one progress line per
# finished run. Then the same plan with a run timeout shorter than any run: every run is
# reported failed, the table is still written, and the exit code says so.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$SRC"
python3 - "$SRC" "$WORK/mini.json" <<'PY'
import json, sys
src, out = sys.argv[1], sys.argv[2]
c = json.load(open(f"{src}/scenarios/wind-sweep.json"))
c.update(name="mini", scenario=f"{src}/scenarios/figure-eight.json", deploy=f"{src}/deploy/single-process.json",
         duration_s=22.0, wind_speeds_km_h=[0, 30])
json.dump(c, open(out, "w"))
c.update(name="mini-timeout", run_timeout_s=1.0, duration_s=60.0)
json.dump(c, open(out.replace("mini", "mini-timeout"), "w"))
PY
"$TANDEM" campaign "$WORK/mini.json" --runs-dir "$WORK/runs" > "$WORK/out.txt" 2> "$WORK/err.txt" \
  || { cat "$WORK/err.txt"; fail "campaign failed"; }
out="$WORK/runs/mini"
for f in campaign.md campaign.svg campaign.json s1-w000.0/summary.json s2-w030.0/summary.json s2-w030.0/scenario.json; do
  [ -s "$out/$f" ] || fail "no $f"
done
[ "$(grep -c '^| payload' "$out/campaign.md")" = 4 ] || { cat "$out/campaign.md"; fail "expected 4 rows"; }
grep -q "4/4 runs done, 0 failed" "$WORK/err.txt" || { cat "$WORK/err.txt"; fail "no final progress line"; }
python3 - "$out/campaign.json" <<'PY' || fail "campaign.json"
import json, sys
j = json.load(open(sys.argv[1]))
assert len(j["runs"]) == 4 and all(r["ok"] for r in j["runs"]), j["runs"]
assert all(r["tracking_rms_after_20_s_m"] >= 0 for r in j["runs"])
assert len(j["series"]) == 2
PY
grep -q '"v_world_m_s"\|constant_v_world_m_s' "$out/s1-w030.0/scenario.json" || fail "run config has no wind"
python3 -c "import json,sys; e=json.load(open(sys.argv[1])); assert abs(e['wind']['constant_v_world_m_s'][0]-30/3.6)<1e-9 and e['wind']['windows']==[] and e['payload']['mass_kg']==3.0" \
  "$out/s2-w030.0/scenario.json" || fail "run config of s2-w030.0"

set +e
"$TANDEM" campaign "$WORK/mini-timeout.json" --runs-dir "$WORK/runs" > "$WORK/out2.txt" 2> "$WORK/err2.txt"
rc=$?
set -e
[ "$rc" = 2 ] || { cat "$WORK/err2.txt"; fail "expected exit code 2 when every run failed, got $rc"; }
[ "$(grep -c 'failed: killed after the run timeout' "$WORK/err2.txt")" = 4 ] || { cat "$WORK/err2.txt"; fail "each failed run must be reported"; }
grep -q "failed: killed after the run timeout" "$WORK/runs/mini-timeout/campaign.md" || fail "the table must list failed runs"
echo "PASS: campaign of 4 runs, and a campaign whose runs all fail"
