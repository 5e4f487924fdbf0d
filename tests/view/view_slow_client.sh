#!/usr/bin/env bash
# view_slow_client.sh DDS: a slow client never holds up a lock-step run. With `tandem view` on the
# domain (the default rates, a 64 KiB queue per client), the same 6 s lock-step run
# (figure-eight.json, one process) three times: with no client, with a client that stops reading
# its socket for the whole run, and with no client again. The run with the stalled client must
# not take longer than 1.5 x the slower run without (the machine's noise), the stalled client
# must receive status messages about its drops once it reads again, and a client that connects
# late (after that run) must get every channel's advertisement and the data and time messages of a
# further run (the view's clock starts anew with it).
# (What the viewer itself costs a run, client or not, is what tests/bench/bench_view.sh measures.)
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/view_lib.sh"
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

serve_view "$WORK/view.txt" view --dds "$dds" --domain "$DOMAIN" --port 0 --queue-bytes 65536
base1=$(run base1)
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --stall-s 300 --idle-exit-s 3 --max-wait-s 600 --expect-drops \
  --out "$WORK/slow.json" >"$WORK/slow.txt" 2>&1 &
slow_pid=$!
PIDS+=($slow_pid)
wait_for_line "$WORK/slow.txt" "^client: subscribed" 60
slow=$(run slow)
# The run is over: the stalled client (its stall outlasts any run) reads again on SIGUSR2.
kill -USR2 "$slow_pid" 2>/dev/null || true
wait "$slow_pid" || { cat "$WORK/slow.txt" "$WORK/view.txt"; fail "the stalled client's checks failed"; }
# A client that connects late (long after the channels were advertised and data flowed) gets
# every advertisement and the data of the next run.
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 3 --max-wait-s 300 --min-messages 100 \
  --expect-channels $((ntopics + 2)) --expect-time >"$WORK/late.txt" 2>&1 &
late_pid=$!
PIDS+=($late_pid)
wait_for_line "$WORK/late.txt" "^client: subscribed" 60
run late >/dev/null
late_rc=0
wait "$late_pid" || late_rc=$?
base2=$(run base2)
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/view.txt" "$WORK/slow.txt"
echo "late client: $(cat "$WORK/late.txt")"
[ "$late_rc" = 0 ] || fail "the late client's checks failed"
echo "wall time of the 6 s run with tandem view: no client $base1 s and $base2 s, a stalled client $slow s"
awk -v s="$slow" -v a="$base1" -v b="$base2" 'BEGIN { m = a > b ? a : b; exit !(s <= 1.5 * m) }' ||
  fail "the run with a stalled client took $slow s, more than 1.5 x the slower run without a client ($base1, $base2)"
echo "view_slow_client: OK"
