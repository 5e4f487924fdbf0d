#!/usr/bin/env bash
# track_flood.sh DDS: malformed obstacle tracks mixed into a lock-step run change nothing.
#
# Two lock-step runs of scenarios/figure-eight-external.json (5 s), each with `tandem inject
# --lockstep` playing external source 7 in a process of its own: the clean file holds one good
# obstacle near the payload's path at every controller tick (it activates task 1); the flood
# file holds the same rows plus malformed ones: NaN, Inf, huge (outside the source's bounds),
# stale (older than the source's 0.5 s maximum age), stamped in the future, and tracks that
# name an undeclared source. Every component's per-step digests must equal the clean run's
# (the player's own stream excepted: it plays another file by construction), and the summary
# must count every bad sample by its cause.
source "$(dirname "$0")/lib.sh"
dds="$1"
acquire_domain
python3 - "$WORK" <<'PY'
import sys
work = sys.argv[1]
head = "t_s,source_id,track_id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ex_m,ey_m,ez_m,stamp_s,valid_s"
clean, flood = [head], [head]
expected = {"non_finite": 0, "out_of_bounds": 0, "future_stamp": 0, "stale": 0, "undeclared_source": 0}
# The controller ticks at steps floor(j * 1000 / 60): one good row at each tick up to 4 s,
# 1.5 m beside the payload's start, inside the activation radius.
for j in range(0, 241):
    t = (j * 1000 // 60) / 1000.0
    good = f"{t:.3f},7,1,6.0,0.5,1.5,0,0,0,0.2,0.2,0.2,{t:.3f},0.5"
    clean.append(good)
    flood.append(good)
    if j % 4 == 0 and j > 30:   # every fourth tick after 0.5 s, one malformed row, by turns
        kind = (j // 4) % 6
        if kind == 0:
            flood.append(f"{t:.3f},7,11,nan,0.5,1.5,0,0,0,0,0,0,{t:.3f},0.5"); expected["non_finite"] += 1
        elif kind == 1:
            flood.append(f"{t:.3f},7,12,6.0,0.5,1.5,inf,0,0,0,0,0,{t:.3f},0.5"); expected["non_finite"] += 1
        elif kind == 2:
            flood.append(f"{t:.3f},7,13,1e12,0.5,1.5,0,0,0,0,0,0,{t:.3f},0.5"); expected["out_of_bounds"] += 1
        elif kind == 3:
            flood.append(f"{t:.3f},7,14,6.5,2.0,1.0,0,0,0,0,0,0,{t - 2.0:.3f},5.0"); expected["stale"] += 1
        elif kind == 4:
            flood.append(f"{t:.3f},7,15,6.5,2.0,1.0,0,0,0,0,0,0,{t + 5.0:.3f},0.5"); expected["future_stamp"] += 1
        else:
            flood.append(f"{t:.3f},99,16,6.5,2.0,1.0,0,0,0,0,0,0,{t:.3f},0.5"); expected["undeclared_source"] += 1
open(f"{work}/clean.csv", "w").write("\n".join(clean) + "\n")
open(f"{work}/flood.csv", "w").write("\n".join(flood) + "\n")
import json
json.dump(expected, open(f"{work}/expected.json", "w"))
print("bad rows:", expected)
PY
run_with() {  # run_with FILE NAME
  "$TANDEM" inject --lockstep "$1" --scenario "$SRC/scenarios/figure-eight-external.json" \
    --deploy "$SRC/deploy/single-process-with-player.json" --dds "$dds" --domain "$DOMAIN" --duration-s 5 \
    --runs-dir "$WORK/runs" --name "$2" >"$WORK/$2-inject.txt" 2>&1 &
  local inj=$!
  PIDS+=("$inj")
  "$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --deploy "$SRC/deploy/single-process-with-player.json" \
    --process all --dds "$dds" --domain "$DOMAIN" --duration-s 5 --runs-dir "$WORK/runs" --name "$2" --no-progress \
    >"$WORK/$2.txt" 2>&1 || { cat "$WORK/$2.txt" "$WORK/$2-inject.txt"; fail "$2 run failed"; }
  wait "$inj" || { cat "$WORK/$2-inject.txt"; fail "$2: inject failed"; }
}
run_with "$WORK/clean.csv" clean
run_with "$WORK/flood.csv" flood
mv "$WORK/runs/clean/digests/tracks-7.u64" "$WORK/clean-player.u64"
mv "$WORK/runs/flood/digests/tracks-7.u64" "$WORK/flood-player.u64"
compare_digests "$WORK/runs/clean" "$WORK/runs/flood"
python3 - "$WORK" <<'PY' || fail "summary check"
import json, sys
work = sys.argv[1]
expected = json.load(open(f"{work}/expected.json"))
for name, want in (("clean", {k: 0 for k in expected}), ("flood", expected)):
    s = json.load(open(f"{work}/runs/{name}/summary.json"))
    got = s["obstacle_tracks"]["rejected_by_cause"]
    print(name, "rejected by cause:", got)
    assert got == want, f"{name}: rejected {got}, expected {want}"
    det = [d for d in s["obstacle_detections"] if d["source_id"] == 7]
    assert det, f"{name}: the good external track did not activate task 1: {s['obstacle_detections']}"
print("detections of source 7:", det)
PY
