# Shared by the view tests (sourced after ../integration/lib.sh).

# serve_view LOG ARGS...: starts `tandem ARGS...` (a `view` command line) with its output in LOG
# and waits until it serves; sets view_pid and port (the one it printed: tests ask for --port 0).
serve_view() {
  local log="$1"
  shift
  "$TANDEM" "$@" >"$log" 2>&1 &
  view_pid=$!
  PIDS+=($view_pid)
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's|.*ws://127.0.0.1:\([0-9]*\).*|\1|p' "$log" | head -1)
    [ -n "$port" ] && return 0
    sleep 0.1
  done
  cat "$log"
  fail "tandem $* did not start"
}
