#!/usr/bin/env bash
# view_live.sh HOW DEPLOY DDS SECONDS: `tandem view` on a lock-step run of figure-eight.json
# (HOW = run | launch, DEPLOY from deploy/, DDS vendor, SECONDS simulated), watched by Foxglove's
# own client (client.mjs): every channel subscribed and every message decoded with its advertised
# schema; vehicle and payload positions equal to the run's timeseries.csv at the same steps;
# time messages in lock-step (non-decreasing, timestamps = header.step x 1 ms); the scene against
# the vehicle states. Then the run's recording served by `tandem view FILE` must deliver the
# file's messages in the file's order, and refuse the client's advertise of an obstacle track
# (client publishing is off).
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/view_lib.sh"
how="$1" deploy="$2" dds="$3" seconds="${4:-3}"
[ -d "$SRC/tests/view/node_modules/@foxglove/ws-protocol" ] || { echo "SKIPPED: npm ci in tests/view first"; exit 77; }
acquire_domain
serve_view "$WORK/view.txt" view --dds "$dds" --domain "$DOMAIN" --port 0
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 5 --max-wait-s 240 --run-dir "$WORK/runs/run" \
  --expect-time --expect-scene --min-messages 100 >"$WORK/client.txt" 2>&1 &
client_pid=$!
PIDS+=($client_pid)
wait_for_line "$WORK/client.txt" "^client: subscribed" 60
if [ "$how" = launch ]; then where=("$SRC/deploy/$deploy"); else where=(--deploy "$SRC/deploy/$deploy"); fi
start=$(date +%s.%N)
"$TANDEM" "$how" "${where[@]}" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" \
  --duration-s "$seconds" --runs-dir "$WORK/runs" --name run --no-progress --record >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "run failed"; }
echo "run: $(echo "$(date +%s.%N) - $start" | bc) s wall for $seconds s simulated"
wait "$client_pid" || { cat "$WORK/client.txt" "$WORK/view.txt"; fail "the live client's checks failed"; }
cat "$WORK/client.txt"
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/view.txt"

# The recording of the same run, from its file, every message (--max-rate-hz 0), 4x the pace, with
# a queue that holds the whole file (the client decodes slower than 4x a 1 kHz run).
serve_view "$WORK/fview.txt" view "$WORK/runs/run/run.mcap" --port 0 --max-rate-hz 0 --rate 4 --queue-bytes 536870912
fview_pid=$view_pid
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 5 --max-wait-s 240 --mcap "$WORK/runs/run/run.mcap" \
  --expect-time --publish-track --expect-refused >"$WORK/fclient.txt" 2>&1 || { cat "$WORK/fclient.txt" "$WORK/fview.txt"; fail "the file client's checks failed"; }
cat "$WORK/fclient.txt"
wait "$fview_pid" || { cat "$WORK/fview.txt"; fail "tandem view FILE failed"; }
cat "$WORK/fview.txt"
echo "view_live: OK"
