#!/usr/bin/env bash
# obstacle_in.sh VENDOR: a ROS 2 node's obstacle enters an asynchronous run through the bridge.
# ros2_fastdds_peer (fastddsgen -typeros2 of msg2idl's IDL, nothing of tandem) publishes
# tandem_msgs/msg/ObstacleTrackSet on rt/tandem/external/obstacle_tracks, source 7 (declared in
# scenarios/figure-eight-external.json), moving from (6, 12, 4) to (6, 4, 4) in 6 s, as
# tests/integration/external_client.sh's clients do on tandem's own topic; the run on VENDOR
# hosts the bridge (deploy/single-process-ros2.json, republishing only the payload state: an
# async run is paced by the wall clock, and on the loaded 2-core test machine bridging every
# topic in the run's one process delays its steps enough to change the flight). Checks: the bridge took sets from ROS 2;
# task 1 activates (V above varsigma = 0.001); the summary lists a detection of source 7 and the
# monitor's distance to it; the tracks' counts (used, rejected by cause) are printed.
source "$TANDEM_SOURCE_DIR/tests/integration/lib.sh"
vendor="$1"
acquire_domain
python3 - "$SRC/deploy/single-process-ros2.json" "$WORK/deploy.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
[bridge] = [c for c in d["components"] if c["kind"] == "ros2_bridge"]
bridge["settings"] = {"topics": ["tandem/payload_state"], "inputs": ["obstacle_tracks"]}
json.dump(d, open(sys.argv[2], "w"), indent=2)
PY
"$FASTDDS_PEER" obstacles "$DOMAIN" 7 18 6 12 4 6 4 4 6 >"$WORK/peer.txt" 2>&1 &
PIDS+=($!); peer=$!
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --dds "$vendor" --mode async --rtf 1 \
  --deploy "$WORK/deploy.json" --domain "$DOMAIN" --duration-s 16 --runs-dir "$WORK/runs" --name run \
  --no-progress >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "async run failed"; }
wait "$peer" || { cat "$WORK/peer.txt"; fail "ros2_fastdds_peer failed"; }
cat "$WORK/peer.txt"
grep "ros2_bridge" "$WORK/out.txt" || fail "the bridge reported nothing"
grep -Eq "ros2_bridge .* [1-9][0-9]* obstacle track sets from ROS 2" "$WORK/out.txt" || fail "no set came from ROS 2"
python3 "$SRC/tests/integration/outside_detection.py" "$WORK/runs/run" 7 || fail "the run and the ROS 2 obstacle"
