# Sourced by the security attack tests (after tests/integration/lib.sh, with PROBE, vendor and
# DOMAIN set): security_probe processes driven through fifos.

# start NAME ARGS...: a probe reading its stdin from a fifo held open by this shell.
declare -A FD
start() {
  local name="$1"
  shift
  mkfifo "$WORK/$name.in"
  "$PROBE" "$@" --dds "$vendor" --domain "$DOMAIN" <"$WORK/$name.in" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  PIDS+=($!)
  exec {fd}>"$WORK/$name.in"
  FD[$name]=$fd
}
# stop NAME: closes the probe's stdin, which ends it.
stop() { eval "exec ${FD[$1]}>&-"; }
# wait_for FILE REGEX SECONDS: until a line of FILE matches (observable condition, no sleep-for-time).
wait_for() {
  local deadline=$((SECONDS + $3))
  until grep -qE "$2" "$1" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] || { cat "$WORK"/*.out "$WORK"/*.err >&2; fail "timeout waiting for '$2' in $(basename "$1")"; }
    sleep 0.1
  done
}
