#!/usr/bin/env bash
# bridge_echo.sh VENDOR: an 8 s lock-step run of figure-eight.json with the ROS 2 bridge on VENDOR
# (deploy/ros2-bridge-process.json: the bridge's process starts first, the simulation's once the
# ROS 2 graph has discovered it), watched as a ROS 2 graph would:
#  - ros2_fastdds_peer (fastddsgen -typeros2 of msg2idl's IDL) and ros2_cyclone_peer (idlc of
#    the same, renamed to rmw's DDS names) subscribe to rt/tandem/vehicle_{1,2}/state and
#    rt/tandem/payload_state by the ROS 2 type names;
#  - `tandem record --ros2` records the run's vehicle and payload states.
# Checks: both peers and the recording hold p_world_m of both vehicles and the payload equal to
# the run's timeseries.csv at the same steps (its 10 significant digits), from the first 40 % of
# the run on (compare_timeseries.py); the bridge's bytes equal @foxglove/rosmsg2-serialization's
# (cdr_check.mjs); the recording decodes with its ros2msg schemas (mcap_check.mjs).
source "$TANDEM_SOURCE_DIR/tests/integration/lib.sh"
vendor="$1"
here="$(cd "$(dirname "$0")" && pwd)"
[ -d "$here/node_modules/@foxglove/rosmsg2-serialization" ] || fail "run 'npm ci' in $here (deploy/run-tests.sh does)"
acquire_domain
"$FASTDDS_PEER" echo "$DOMAIN" 90 >"$WORK/fastdds.txt" 2>"$WORK/fastdds.err" &
PIDS+=($!); fpeer=$!
"$CYCLONE_PEER" "$DOMAIN" 90 >"$WORK/cyclone.jsonl" 2>"$WORK/cyclone.err" &
PIDS+=($!); cpeer=$!
"$TANDEM" record --ros2 --dds "$vendor" --domain "$DOMAIN" --mode lockstep -o "$WORK/ros2.mcap" \
  --topics tandem/vehicle_state,tandem/payload_state >"$WORK/record.txt" 2>&1 &
PIDS+=($!); rec=$!
# The bridge's process first: its participant and the subscribers discover each other before
# the run's first sample makes the bridge's writers (docs/ros2.md, "Seeing the first step").
run=(--scenario "$SRC/scenarios/figure-eight.json" --deploy "$SRC/deploy/ros2-bridge-process.json" --dds "$vendor"
     --domain "$DOMAIN" --duration-s "${BRIDGE_RUN_S:-8}" --runs-dir "$WORK/runs" --name run --run-id "$$"
     --no-progress)
"$TANDEM" run "${run[@]}" --process bridge >"$WORK/bridge.txt" 2>&1 &
PIDS+=($!); bridge=$!
wait_for_line "$WORK/fastdds.err" "discovered participant tandem-bridge" 30  # fails the test naming the line
sleep 3  # three of Fast DDS's 1 s SEDP heartbeats: endpoint discovery repaired where its first exchange raced
echo "simulation starts $(date +%s.%N)" >&2
"$TANDEM" run "${run[@]}" --process sim >"$WORK/run.txt" 2>&1 || { cat "$WORK/run.txt"; fail "the run failed"; }
wait "$bridge" || { cat "$WORK/bridge.txt"; fail "the bridge's process failed"; }
echo "run ended $(date +%s.%N)" >&2
grep "ros2_bridge" "$WORK/bridge.txt" || fail "the bridge reported nothing"
sleep 1
kill -TERM "$rec"; wait "$rec" || { cat "$WORK/record.txt"; fail "tandem record --ros2 failed"; }
wait "$fpeer" || { cat "$WORK/fastdds.err"; fail "ros2_fastdds_peer failed"; }
wait "$cpeer" || { cat "$WORK/cyclone.err"; fail "ros2_cyclone_peer failed"; }
cat "$WORK/fastdds.err" "$WORK/cyclone.err"
"$NODE" "$here/cdr_check.mjs" "$ROS2_PACKAGE" "$WORK/cyclone.jsonl" || fail "CDR bytes"
"$NODE" "$here/mcap_check.mjs" "$WORK/ros2.mcap" "$ROS2_PACKAGE" >"$WORK/mcap.txt" || fail "the --ros2 recording"
"$ROS2_PYTHON" "$here/compare_timeseries.py" "$WORK/runs/run/timeseries.csv" \
  "ros2_fastdds_peer=$WORK/fastdds.txt" "ros2_cyclone_peer=$WORK/cyclone.jsonl" "record --ros2=$WORK/mcap.txt" ||
  fail "values differ from timeseries.csv"
