#!/usr/bin/env bash
# city_avoidance.sh [DEPLOY]: the whole city run (scenarios/city.json, 150 s, the paper's Fig. 11)
# in one process on the local transport, checked from its summary.json:
# - task 1 activates at both buildings (a detection while the reference passes each one);
# - no vehicle, cable node or the payload is ever inside a building (min clearance > 0 and no
#   sample with a body inside), by the monitor's fidelity block;
# - the payload arrives on time: at the end it is within 0.5 m of the last waypoint.
source "$(dirname "$0")/lib.sh"
deploy="${1:-single-process.json}"
acquire_domain
"$TANDEM" run --scenario "$SRC/scenarios/city.json" --deploy "$SRC/deploy/$deploy" --dds local --domain "$DOMAIN" \
  --runs-dir "$WORK/runs" --name run --no-progress --no-digests >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "run failed"; }
python3 - "$WORK/runs/run/summary.json" "$WORK/runs/run/timeseries.csv" "$SRC/scenarios/city.json" <<'PY' || fail "city checks"
import csv, json, math, sys
summary, series, scenario = json.load(open(sys.argv[1])), list(csv.DictReader(open(sys.argv[2]))), json.load(open(sys.argv[3]))
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
check(summary["exit"] == "done", "run completed")
b = summary["fidelity"]["buildings"]
check(b is not None and b["boxes"] == 2, "two buildings measured")
check(b["min_clearance_m"] > 0, f"min clearance {b['min_clearance_m']:.3f} m ({b['body_of_min']} at {b['t_of_min_s']:.1f} s) > 0")
check(b["samples_with_a_body_inside"] == 0, f"{b['samples_with_a_body_inside']} samples with a body inside a building")
# A detection while the reference passes each building (its y span, widened by the activation radius).
refs = {round(float(r["t_s"]), 3): float(r["ref_y_m"]) for r in series}
for bld in scenario["obstacles"][0]["buildings"]:
    y0, y1 = bld["min_world_m"][1] - 4.0, bld["max_world_m"][1] + 4.0
    hit = [d for d in summary["obstacle_detections"]
           if any(y0 <= y <= y1 for t, y in refs.items() if d["t_s"] <= t <= d["t_last_active_s"])]
    check(len(hit) > 0, f"task 1 active near the building at y [{bld['min_world_m'][1]}, {bld['max_world_m'][1]}]: "
                        + ", ".join(f"{d['t_s']:.1f}-{d['t_last_active_s']:.1f} s" for d in hit))
last = series[-1]
goal = scenario["reference"]["waypoints"][-1]["p_m"]
miss = math.dist([float(last[k]) for k in ("payload_x_m", "payload_y_m", "payload_z_m")], goal)
check(miss < 0.5, f"payload {miss:.3f} m from the last waypoint {goal} at t = {float(last['t_s']):.2f} s")
sys.exit(0 if ok else 1)
PY
