#!/usr/bin/env bash
# view_secure.sh DDS: `tandem view --secure DIR` on a secured lock-step run (figure-eight.json,
# one process per component, 10 s; one process would end before a viewer's handshake, since a
# lock-step run never waits for a viewer): with the recorder identity of `tandem security init` it serves the run, and
# Foxglove's client decodes it (positions equal to timeseries.csv, time messages); an unsecured
# `tandem view` on the same domain at the same time gets nothing (0 messages published).
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/view_lib.sh"
dds="$1"
[ -d "$SRC/tests/view/node_modules/@foxglove/ws-protocol" ] || { echo "SKIPPED: npm ci in tests/view first"; exit 77; }
acquire_domain
pki="$WORK/pki"
"$TANDEM" security init "$pki" --deploy "$SRC/deploy/per-component.json" >/dev/null || fail "security init"
start_view() {  # start_view NAME ARGS...: sets NAME_pid and port
  local name="$1"; shift
  serve_view "$WORK/$name.txt" view --dds "$dds" --domain "$DOMAIN" --port 0 "$@"
  eval "${name}_pid=$view_pid"
}
start_view plain
start_view secure --secure "$pki"
node "$SRC/tests/view/client.mjs" "ws://127.0.0.1:$port" --idle-exit-s 5 --max-wait-s 300 --run-dir "$WORK/runs/run" \
  --expect-time --min-messages 100 >"$WORK/client.txt" 2>&1 &
client_pid=$!
PIDS+=($client_pid)
wait_for_line "$WORK/client.txt" "^client: subscribed" 60
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" --duration-s 10 --secure "$pki" \
  --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/run.txt" 2>&1 || { cat "$WORK/run.txt"; fail "secured run failed"; }
wait "$client_pid" || { cat "$WORK/client.txt" "$WORK/secure.txt"; fail "the client of the secured view failed"; }
cat "$WORK/client.txt"
kill -TERM "$plain_pid" "$secure_pid"
wait "$plain_pid" "$secure_pid" || true
cat "$WORK/secure.txt" "$WORK/plain.txt"
grep -q "^view: 0 messages published" "$WORK/plain.txt" || fail "an unsecured view received data of a secured run"
echo "view_secure: OK"
