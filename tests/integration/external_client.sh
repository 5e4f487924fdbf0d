#!/usr/bin/env bash
# external_client.sh RUN_DDS CLIENT: an outside application moves an obstacle onto the
# payload's path during an asynchronous run of scenarios/figure-eight-external.json.
#   CLIENT = path of tests/external/cyclone_obstacle_client (plain C, libddsc only, no tandem),
#            of tests/external/fastdds_obstacle_client (C++, libfastrtps/libfastcdr only, no
#            tandem; the same arguments), or "inject-fastdds" (tandem inject --pattern on Fast DDS).
# The obstacle (source 7, track 1) moves from (6, 12, 4) to (6, 4, 4) during the first 6 s,
# then stays. Checks: task 1 activates (V above varsigma = 0.001); the summary lists a
# detection of source 7; the formation centre's minimum distance to the obstacle stays above
# BOUND_M = 1.5 m. The undisturbed formation (the same 16 s in-process, no external source)
# passes closer than the bound to the obstacle's final position, which the test checks too,
# so the bound is one that only avoidance can keep.
source "$(dirname "$0")/lib.sh"
run_dds="$1" client="$2"
BOUND_M=1.5
acquire_domain
if [ "$client" = "inject-fastdds" ]; then
  # p(t) = (6, 12, 4) + (0, -4/3, 0) t for 6 s, then a second pattern holding (6, 4, 4).
  ( "$TANDEM" inject --pattern --dds fastdds --domain "$DOMAIN" --source-id 7 --track-id 1 --position 6,12,4 \
      --velocity 0,-1.3333333,0 --rate-hz 20 --for-s 6 --valid-s 0.5 --sets &&
    "$TANDEM" inject --pattern --dds fastdds --domain "$DOMAIN" --source-id 7 --track-id 1 --position 6,4,4 \
      --velocity 0,0,0 --rate-hz 20 --for-s 10 --valid-s 0.5 --sets ) >"$WORK/client.txt" 2>&1 &
else
  "$client" "$DOMAIN" 7 18 6 12 4 6 4 4 6 >"$WORK/client.txt" 2>&1 &
fi
PIDS+=($!)
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --dds "$run_dds" --mode async --rtf 1 \
  --deploy "$SRC/deploy/single-process.json" --domain "$DOMAIN" --duration-s 16 --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "async run failed"; }
wait "${PIDS[-1]}" || { cat "$WORK/client.txt"; fail "the external client failed"; }
cat "$WORK/client.txt"
# The undisturbed formation, in-process (no DDS, no external source), over the same 16 s.
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --deploy "$SRC/deploy/single-process.json" --dds local --duration-s 16 --runs-dir "$WORK/runs" \
  --name undisturbed --no-progress >"$WORK/undisturbed.txt" 2>&1 || { cat "$WORK/undisturbed.txt"; fail "undisturbed run failed"; }
python3 - "$WORK" "$BOUND_M" <<'PY' || fail "check"
import csv, math, sys
work, bound = sys.argv[1], float(sys.argv[2])
def centre_distance(row, p):
    c = [(float(row[f"v1_{a}_m"]) + float(row[f"v2_{a}_m"]) + float(row[f"payload_{a}_m"])) / 3 for a in "xyz"]
    return math.dist(c, p)
rows = list(csv.DictReader(open(f"{work}/runs/undisturbed/timeseries.csv")))
undisturbed = min(centre_distance(r, (6, 4, 4)) for r in rows if float(r["t_s"]) >= 6)
print(f"undisturbed formation centre to (6, 4, 4): {undisturbed:.2f} m")
assert undisturbed < bound, f"the undisturbed formation passes {undisturbed:.2f} m away: the bound {bound} m tests nothing"
PY
python3 "$SRC/tests/integration/outside_detection.py" "$WORK/runs/run" 7 --clear-of "$BOUND_M" || fail "the run and its outside obstacle"
