#!/usr/bin/env bash
# view_first_step.sh DDS REPEATS SECONDS [SPINNERS]: how soon a live view sees a run that starts
# after it. Each repeat serves `tandem view --dds DDS`, subscribes Foxglove's client
# (tests/view/client.mjs), then runs figure-eight.json for SECONDS simulated in one process
# (deploy/single-process.json) and prints how long after the run's start the client's first
# message came, and the first vehicle-state step it received ("none": nothing during the run).
# SPINNERS busy loops load the machine meanwhile (default 0; each ends with the script).
# Not a test: the measurement in docs/known-limitations.md.
#   TANDEM=build/components/app/tandem TANDEM_SOURCE_DIR=. tests/bench/view_first_step.sh fastdds 14 6 3
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/../view/view_lib.sh"
dds="$1" repeats="$2" seconds="$3" spinners="${4:-0}"
[ -d "$SRC/tests/view/node_modules/@foxglove/ws-protocol" ] || fail "npm ci in tests/view first"
acquire_domain
for _ in $(seq "$spinners"); do
  sh -c 'while :; do :; done' &
  PIDS+=($!)
done
echo "machine: $(nproc) cores, $spinners spinners, $dds, $seconds s simulated per run"
for r in $(seq "$repeats"); do
  rm -rf "$WORK/runs" "$WORK/client.txt" "$WORK/summary.json"
  serve_view "$WORK/view.txt" view --dds "$dds" --domain "$DOMAIN" --port 0
  node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 3 --max-wait-s 30 \
    --out "$WORK/summary.json" >"$WORK/client.txt" 2>&1 &
  client_pid=$!
  wait_for_line "$WORK/client.txt" "^client: subscribed" 60
  start_ms=$(date +%s%3N)
  "$TANDEM" run --deploy "$SRC/deploy/single-process.json" --scenario "$SRC/scenarios/figure-eight.json" \
    --dds "$dds" --domain "$DOMAIN" --duration-s "$seconds" --runs-dir "$WORK/runs" --name run --no-progress \
    >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "run $r failed"; }
  wall_ms=$(($(date +%s%3N) - start_ms))
  first="none"
  if wait "$client_pid"; then
    first=$(python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
delay_s = (s["first_message_unix_ms"] - int(sys.argv[2])) / 1e3
step = s.get("first_vehicle_step", "none")
print(f"{delay_s:.2f} s after the start, step {step}")' "$WORK/summary.json" "$start_ms")
  fi
  kill -TERM "$view_pid"
  wait "$view_pid" || true
  printf 'repeat %d: run %d.%03d s wall, first message %s, load %s\n' "$r" $((wall_ms / 1000)) $((wall_ms % 1000)) \
    "$first" "$(cut -d' ' -f1 /proc/loadavg)"
done
