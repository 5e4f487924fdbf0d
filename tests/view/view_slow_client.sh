#!/usr/bin/env bash
# view_slow_client.sh DDS: a viewer never holds up a lock-step run. The same 6 s lock-step run
# (figure-eight.json, one process) three times: without a viewer, with `tandem view` serving a
# client that stops reading its socket for the whole run (every message, a 256 KiB queue), and
# without again. The run with the stalled client must not take longer than 1.5 x the slower run
# without (the machine's noise), the stalled client must receive status messages about its
# drops once it reads again, and a client that connects in the middle of the run must get every
# channel's advertisement and data.
source "$(dirname "$0")/../integration/lib.sh"
dds="$1"
[ -d "$SRC/tests/view/node_modules/@foxglove/ws-protocol" ] || { echo "SKIPPED: npm ci in tests/view first"; exit 77; }
acquire_domain
ntopics=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['topics']))" "$SRC/idl/topics.json")

run() {  # run NAME: prints the wall time in seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" --duration-s 6 \
    --runs-dir "$WORK/runs" --name "$1" --no-progress >"$WORK/$1.txt" 2>&1 || { cat "$WORK/$1.txt" >&2; fail "run $1 failed"; }
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}

base1=$(run base1)
"$TANDEM" view --dds "$dds" --domain "$DOMAIN" --port 0 --max-rate-hz 0 --scene-rate-hz 1000 --queue-bytes 262144 >"$WORK/view.txt" 2>&1 &
view_pid=$!
PIDS+=($view_pid)
port=""
for _ in $(seq 100); do
  port=$(sed -n 's|.*ws://127.0.0.1:\([0-9]*\).*|\1|p' "$WORK/view.txt" | head -1)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { cat "$WORK/view.txt"; fail "tandem view did not start"; }
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --stall-s 300 --idle-exit-s 3 --max-wait-s 900 --expect-drops \
  --out "$WORK/slow.json" >"$WORK/slow.txt" 2>&1 &
slow_pid=$!
PIDS+=($slow_pid)
sleep 1
# The late client connects 3 s after the run started (the run takes longer than that in wall time).
( sleep 3; node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 3 --max-wait-s 120 --min-messages 100 \
    --expect-channels $((ntopics + 2)) >"$WORK/late.txt" 2>&1; echo $? >"$WORK/late.rc" ) &
late_pid=$!
PIDS+=($late_pid)
slow=$(run slow)
wait "$late_pid" || true
# The run is over: the stalled client (its stall outlasts any run) reads again on SIGUSR2.
kill -USR2 "$slow_pid" 2>/dev/null || true
wait "$slow_pid" || { cat "$WORK/slow.txt" "$WORK/view.txt"; fail "the stalled client's checks failed"; }
base2=$(run base2)
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/view.txt" "$WORK/slow.txt"
echo "late client: $(cat "$WORK/late.txt")"
[ "$(cat "$WORK/late.rc")" = 0 ] || fail "the late client's checks failed"
echo "wall time of the 6 s run: without a viewer $base1 s and $base2 s, with a stalled client $slow s"
awk -v s="$slow" -v a="$base1" -v b="$base2" 'BEGIN { m = a > b ? a : b; exit !(s <= 1.5 * m) }' ||
  fail "the run with a stalled client took $slow s, more than 1.5 x the slower run without ($base1, $base2)"
echo "view_slow_client: OK"
