"""usage: outside_detection.py RUN_DIR SOURCE_ID [--clear-of M] [--no-undeclared]

What every test of an outside obstacle source checks in the run it fed (RUN_DIR/timeseries.csv and
summary.json): task 1 (obstacle avoidance) activated (largest potential V above the scenario's
varsigma, 0.001), the run detected source SOURCE_ID, and the monitor saw its track; with
--clear-of M the formation centre stayed more than M m from it; with --no-undeclared no track of an
undeclared source reached the run. Prints what it found; exits 1 naming the first check that fails.
"""
import argparse
import csv
import json
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("source_id", type=int)
    ap.add_argument("--clear-of", type=float, metavar="M")
    ap.add_argument("--no-undeclared", action="store_true")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(f"{a.run_dir}/timeseries.csv", encoding="utf-8")))
    v_max = max(float(r["potential_V"]) for r in rows)
    print(f"largest V: {v_max:.4f} (varsigma 0.001)")
    s = json.load(open(f"{a.run_dir}/summary.json", encoding="utf-8"))
    print("tracks:", json.dumps(s["obstacle_tracks"]))
    det = [d for d in s["obstacle_detections"] if d["source_id"] == a.source_id]
    print(f"detections of source {a.source_id}:", json.dumps(det))
    mins = [o for o in s["obstacle_min_distance_to_formation_centre"] if o["source_id"] == a.source_id]
    failures = []
    if v_max <= 0.001:
        failures.append("task 1 never activated")
    if not det:
        failures.append(f"no detection of source {a.source_id}: {s['obstacle_detections']}")
    if not mins:
        failures.append(f"the monitor saw no track of source {a.source_id}")
    else:
        print(f"formation centre to source {a.source_id}'s obstacle: at least {mins[0]['min_distance_m']:.2f} m")
        if a.clear_of is not None and mins[0]["min_distance_m"] <= a.clear_of:
            failures.append(f"came within {mins[0]['min_distance_m']:.2f} m (bound {a.clear_of} m)")
    if a.no_undeclared and s["obstacle_tracks"]["rejected_by_cause"].get("undeclared_source", 0) != 0:
        failures.append("a track of an undeclared source reached the run")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
