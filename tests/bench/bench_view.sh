#!/usr/bin/env bash
# bench_view.sh [SECONDS] [DDS] [DEPLOY]: the live view's cost to a run and its latency. In one
# invocation, the same lock-step run of figure-eight.json (DEPLOY, default single-process.json;
# SECONDS simulated, default 10) three times in turn: with no viewer, with `tandem view` serving
# no client, and with `tandem view` serving a client (tests/view/client.mjs) subscribed to every
# channel; the real-time factors side by side (summary.json), with the load of the machine. Then
# an async run (--mode async, paced by the wall clock) with the view and a client, which gives
# the latency from a sample's write to its arrival at the client: arrival time minus the
# VehicleState's header.stamp_ns (the producer's CLOCK_REALTIME at writing in async runs; one
# machine, one clock). A benchmark, not a test: nothing is asserted.
set -euo pipefail
seconds="${1:-10}" dds="${2:-cyclonedds}" deploy="${3:-single-process.json}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tandem="${TANDEM:-${TANDEM_BUILD_DIR:-$repo/build}/components/app/tandem}"
work="$(mktemp -d /tmp/tandem-bench-view.XXXXXX)"
pids=()
trap 'for p in "${pids[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT
source "$repo/tests/support/test_domain.sh"
acquire_domain
echo "machine: $(nproc) cpus; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
rtf() { python3 -c "import json,sys; print('%.3f' % json.load(open(sys.argv[1]))['real_time_factor'])" "$work/$1/summary.json"; }
run() {  # run NAME [MODE]
  "$tandem" launch "$repo/deploy/$deploy" --scenario "$repo/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" \
    --duration-s "$seconds" --runs-dir "$work" --name "$1" --mode "${2:-lockstep}" --no-progress >"$work/$1.txt" 2>&1 ||
    { cat "$work/$1.txt"; echo "bench: run $1 failed" >&2; exit 1; }
}
start_view() {  # start_view MODE: sets port
  "$tandem" view --dds "$dds" --domain "$DOMAIN" --port 0 --mode "$1" >"$work/view-$1.txt" 2>&1 &
  view_pid=$!
  pids+=($view_pid)
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's|.*ws://127.0.0.1:\([0-9]*\).*|\1|p' "$work/view-$1.txt" | head -1)
    [ -n "$port" ] && break
    sleep 0.1
  done
}
run none
echo "no viewer:                      real-time factor $(rtf none) (load $(cut -d' ' -f1 /proc/loadavg))"
start_view lockstep
run idle
echo "tandem view, no client:         real-time factor $(rtf idle) (load $(cut -d' ' -f1 /proc/loadavg))"
node "$repo/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 3 --out "$work/client.json" >"$work/client.txt" 2>&1 &
client_pid=$!
pids+=($client_pid)
sleep 2
run client
wait "$client_pid" || true
echo "tandem view, a client on all:   real-time factor $(rtf client) (load $(cut -d' ' -f1 /proc/loadavg)); $(cat "$work/client.txt")"
kill "$view_pid"; wait "$view_pid" 2>/dev/null || true
start_view async
node "$repo/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 3 --out "$work/async.json" >"$work/async.txt" 2>&1 &
client_pid=$!
pids+=($client_pid)
sleep 2
run async async
wait "$client_pid" || true
python3 - "$work/async.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
l = s.get("latency_ms")
print("async run, write to arrival at the client (vehicle_state, ms):",
      "n/a" if not l else "n %d, median %.2f, p90 %.2f, p99 %.2f, max %.2f" % (l["n"], l["p50"], l["p90"], l["p99"], l["max"]))
PY
kill "$view_pid"; wait "$view_pid" 2>/dev/null || true
