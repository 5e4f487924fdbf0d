#!/usr/bin/env bash
# tandem campaign --executor local on small campaigns (local transport, in-process runs):
#  1. the wind sweep's file at 22 s and two wind levels (the RMS is taken after 20 s): every
#     point's row, its configuration (wind, mass), the knee lines, the SVG and the JSON, the
#     progress lines;
#  2. resumable: a point's result removed, the same command runs that point alone ("3 from
#     before") and campaign.json comes out byte for byte the same;
#  3. a point rerun alone (tandem campaign run-point FILE INDEX, another directory) reproduces
#     bit for bit: its final digest and measures equal the campaign's;
#  4. the gust Monte Carlo with --samples 3: seeded draws, per-point seeds, the cell statistics;
#  5. a parameter path the scenario does not have: an error naming the file and JSON path
#     before any run starts (no point directory);
#  6. a run timeout shorter than any run: every point reported failed, the table still written,
#     exit code 2.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
cd "$WORK"
python3 - "$SRC" "$WORK" <<'PY'
import json, sys
src, work = sys.argv[1], sys.argv[2]
c = json.load(open(f"{src}/scenarios/wind-sweep.json"))
c.update(name="mini", scenario=f"{src}/scenarios/figure-eight.json", deploy=f"{src}/deploy/single-process.json", duration_s=22.0)
c["parameters"][1]["values"] = [0, 30]
json.dump(c, open(f"{work}/mini.json", "w"))
t = dict(c, name="mini-timeout", run_timeout_s=1.0, duration_s=60.0)
json.dump(t, open(f"{work}/mini-timeout.json", "w"))
b = json.loads(json.dumps(c))
b["name"] = "bad"
b["parameters"][0]["path"] = "payload.mass_lb"
json.dump(b, open(f"{work}/bad.json", "w"))
g = json.load(open(f"{src}/scenarios/gust-monte-carlo.json"))
g.update(scenario=f"{src}/scenarios/figure-eight.json", deploy=f"{src}/deploy/single-process.json")
json.dump(g, open(f"{work}/gusts.json", "w"))
PY

# 1.
"$TANDEM" campaign mini.json --out "$WORK/mini" > out.txt 2> err.txt || { cat err.txt; fail "campaign failed"; }
out="$WORK/mini"
for f in campaign.md campaign.svg campaign.json campaign-input.json points/p0000/summary.json points/p0003/point.json points/p0003/scenario.json; do
  [ -s "$out/$f" ] || fail "no $f"
done
[ "$(grep -c '^| payload [0-9]' "$out/campaign.md")" = 4 ] || { cat "$out/campaign.md"; fail "expected 4 rows"; }
[ "$(grep -c 'knee at [0-9.]* km/h' "$out/campaign.md")" = 2 ] || { cat "$out/campaign.md"; fail "expected 2 knee lines"; }
grep -q "mini: 4 of 4 done, 0 failed" err.txt || { cat err.txt; fail "no final progress line"; }
python3 - "$out" <<'PY' || fail "campaign.json or a point's configuration"
import json, sys, math
out = sys.argv[1]
j = json.load(open(f"{out}/campaign.json"))
assert len(j["points"]) == 4 and all(p["completed"] and not p["failed"] for p in j["points"]), j["points"]
for p in j["points"]:
    m = p["measures"]
    assert m["rms_m"] == math.sqrt(m["rms_x_m"] ** 2 + m["rms_y_m"] ** 2 + m["rms_z_m"] ** 2) or abs(m["rms_m"] - math.sqrt(m["rms_x_m"] ** 2 + m["rms_y_m"] ** 2 + m["rms_z_m"] ** 2)) < 1e-12
    s = json.load(open(f"{out}/points/{p['name']}/summary.json"))
    assert m["rms_x_m"] == s["payload_tracking_rms_m"]["after_20_s"]["x"] and p["final_digest"] == s["final_digest"]
assert len(j["knee"]["series"]) == 2
e = json.load(open(f"{out}/points/p0003/scenario.json"))
assert e["wind"]["constant_v_world_m_s"] == [30 * (1000 / 3600), 0.0, 0.0] and e["wind"]["windows"] == [] and e["payload"]["mass_kg"] == 3.0, e["wind"]
PY
grep -q "<polyline" "$out/campaign.svg" || fail "the plot has no lines"

# 2. Resume.
cp "$out/campaign.json" ref.json
rm "$out/points/p0002/point.json"
"$TANDEM" campaign mini.json --out "$WORK/mini" > out2.txt 2> err2.txt || { cat err2.txt; fail "resumed campaign failed"; }
grep -q "4 of 4 done (3 from before), 0 failed" err2.txt || { cat err2.txt; fail "the resumed campaign must run only the missing point"; }
cmp ref.json "$out/campaign.json" || fail "the resumed campaign's campaign.json differs"

# 3. A point alone, elsewhere.
"$TANDEM" campaign run-point mini.json 3 --out "$WORK/alone" > alone.txt 2>&1 || { cat alone.txt; fail "run-point"; }
python3 - "$out/points/p0003/point.json" "$WORK/alone/points/p0003/point.json" <<'PY' || fail "the point rerun alone differs"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
assert a == b and a["final_digest"], (a, b)
PY

# 4. The gust Monte Carlo, 3 samples of 22 s.
"$TANDEM" campaign gusts.json --samples 3 --duration-s 22 --out "$WORK/gusts" > g.txt 2> gerr.txt || { cat gerr.txt; fail "gust campaign"; }
python3 - "$WORK/gusts" <<'PY' || fail "gust campaign.json"
import json, sys
out = sys.argv[1]
j = json.load(open(f"{out}/campaign.json"))
assert j["samples"] == 3 and len(j["points"]) == 3 and len(j["cells"]) == 1
seeds = {p["seed"] for p in j["points"]}
assert len(seeds) == 3
for p in j["points"]:
    e = json.load(open(f"{out}/points/{p['name']}/scenario.json"))
    assert e["seed"] == p["seed"], "each point runs with its own scenario seed"
    w = e["wind"]["windows"][0]
    assert w["t_start_s"] == p["parameters"]["onset_s"] and abs(w["t_end_s"] - w["t_start_s"] - p["parameters"]["gust_s"]) < 1e-9
assert j["cells"][0]["measures"]["rms_m"]["n"] == 3
PY
grep -q "^| rms_m | 3 | " "$WORK/gusts/campaign.md" || { cat "$WORK/gusts/campaign.md"; fail "no statistics of rms_m over the 3 samples"; }

# 5. A bad path: error before any run.
set +e
"$TANDEM" campaign bad.json --out "$WORK/bad" > bad.txt 2>&1
rc=$?
set -e
[ "$rc" = 1 ] || { cat bad.txt; fail "a bad parameter path must fail with code 1 (got $rc)"; }
grep -q 'bad.json: \$.parameters\[0\].path: .*mass_lb' bad.txt || { cat bad.txt; fail "the error must name the file and JSON path"; }
[ ! -d "$WORK/bad/points" ] || fail "no point may be prepared when the campaign is bad"

# 6. Timeouts.
set +e
"$TANDEM" campaign mini-timeout.json --out "$WORK/timeout" > out3.txt 2> err3.txt
rc=$?
set -e
[ "$rc" = 2 ] || { cat err3.txt; fail "expected exit code 2 when every point failed, got $rc"; }
[ "$(grep -c 'failed: killed after the run timeout' err3.txt)" = 4 ] || { cat err3.txt; fail "each failed point must be reported"; }
grep -q "killed after the run timeout" "$WORK/timeout/campaign.md" || fail "the table must list failed points"
echo "PASS: local engine: table, knee, resume, a point alone bit for bit, Monte Carlo, bad path, timeouts"
