#!/usr/bin/env bash
# view_publish.sh DDS: a Foxglove client publishes an obstacle track through `tandem view
# --allow-publish` into an asynchronous run of scenarios/figure-eight-external.json (external
# source 7), as tests/integration/external_client.sh's outside applications do over DDS.
# Checks (tests/view/publish_client.mjs): without --allow-publish the track's advertise is refused;
# a velocity command's advertise is refused with and without it; three malformed messages are each
# answered by a status error naming what is wrong and reach no one (the view counts them as
# bad_message; they name source 9, which the run would have counted as undeclared_source). The
# client's track of source 7 comes into the formation's path: task 1 activates and the run's
# summary lists a detection of source 7.
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/view_lib.sh"
dds="$1"
[ -d "$SRC/tests/view/node_modules/@foxglove/ws-protocol" ] || { echo "SKIPPED: npm ci in tests/view first"; exit 77; }
acquire_domain

start_view() {  # start_view NAME [ARGS...]: starts tandem view on the domain; sets view_pid and port
  local name="$1"
  shift
  serve_view "$WORK/$name.txt" view --dds "$dds" --domain "$DOMAIN" --mode async --port 0 "$@"
}

# Publishing off (the default): both advertises refused.
start_view view_off
node "$SRC/tests/view/publish_client.mjs" "ws://127.0.0.1:$port" --expect-refused >"$WORK/off.txt" 2>&1 ||
  { cat "$WORK/off.txt" "$WORK/view_off.txt"; fail "the client's checks without --allow-publish failed"; }
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/off.txt"

# Publishing on, during the run.
start_view view_on --allow-publish
node "$SRC/tests/view/publish_client.mjs" "ws://127.0.0.1:$port" --source-id 7 --for-s 16 >"$WORK/on.txt" 2>&1 &
client_pid=$!
PIDS+=($client_pid)
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --dds "$dds" --mode async --rtf 1 \
  --deploy "$SRC/deploy/single-process.json" --domain "$DOMAIN" --duration-s 16 --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "async run failed"; }
wait "$client_pid" || { cat "$WORK/on.txt" "$WORK/view_on.txt"; fail "the publishing client's checks failed"; }
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/on.txt" "$WORK/view_on.txt"
grep -q "client tracks: [1-9][0-9]* written, 3 refused (bad_message 3)" "$WORK/view_on.txt" ||
  fail "the view did not count the client's tracks and its 3 malformed messages"
python3 "$SRC/tests/integration/outside_detection.py" "$WORK/runs/run" 7 --no-undeclared ||
  fail "the run and the client's obstacle (a malformed client message, source 9, must not reach it)"
echo "view_publish: OK"
