#!/usr/bin/env bash
# live_tracks_lockstep.sh DDS: a lock-step run does not read live tracks, and says so.
#
# Live tracks are async-only by design (docs/async-and-external-tracks.md, "what breaks determinism"): a live
# single update on tandem/obstacle_track has no step, so a lock-step run that read it would
# depend on when it arrived. Two lock-step runs of scenarios/figure-eight-external.json (one
# process, 120 s simulated: a run must last long enough in wall time to match the injector's
# writer, which can take a Fast DDS 2.9 newcomer a second or more, docs/ros2.md, and a one-process
# run steps at 20-40x real time): a clean one, and one during
# which `tandem inject` publishes, live, a valid track of the declared external source 7 right
# beside the payload's start (read in an async run, it activates task 1: tests external.*). Every component's per-step digests must equal the clean
# run's, no detection may name source 7, and the run must say that it ignored the live updates.
# (Outside tracks in lock-step come from a file played at the run's steps: track_flood.sh.)
source "$(dirname "$0")/lib.sh"
dds="$1"
acquire_domain
run() {  # run NAME
  "$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --deploy "$SRC/deploy/single-process.json" \
    --dds "$dds" --domain "$DOMAIN" --duration-s 120 --runs-dir "$WORK/runs" --name "$1" --no-progress \
    >"$WORK/$1.txt" 2>&1 || { cat "$WORK/$1.txt"; fail "$1 run failed"; }
}
run clean
grep -q "ignored .* live tracks" "$WORK/clean.txt" && fail "the clean run reports live updates: $(cat "$WORK/clean.txt")"
"$TANDEM" inject --pattern --source-id 7 --position 6,0.5,1.5 --velocity 0,0,0 --extent 0.2,0.2,0.2 --rate-hz 50 \
  --for-s 120 --valid-s 0.5 --dds "$dds" --domain "$DOMAIN" >"$WORK/inject.txt" 2>&1 &
inj=$!; PIDS+=("$inj")
sleep 1  # the injector is up and publishing before the run starts
run live
kill "$inj" 2>/dev/null || true
compare_digests "$WORK/runs/clean" "$WORK/runs/live"
line=$(grep "ignored .* live tracks" "$WORK/live.txt") || { cat "$WORK/live.txt" "$WORK/inject.txt"; fail "the run did not say it ignored the live updates"; }
echo "$line"
[[ "$line" =~ ignored\ ([0-9]+)\ live\ tracks.*\(sources\ 7\) ]] && [ "${BASH_REMATCH[1]}" -gt 0 ] || fail "unexpected report: $line"
python3 - "$WORK/runs/live/summary.json" <<'PY' || fail "summary check"
import json, sys
s = json.load(open(sys.argv[1]))
det = [d for d in s["obstacle_detections"] if d["source_id"] == 7]
assert not det, f"a lock-step run detected the live track of source 7: {det}"
print("detections:", s["obstacle_detections"])
PY
