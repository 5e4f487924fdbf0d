# Sourced by the security attack tests (after tests/integration/lib.sh, with PROBE, vendor and
# DOMAIN set): security_probe processes driven through fifos.

# start NAME ARGS...: a probe reading its stdin from a fifo held open by this shell.
declare -A FD PID_OF
start() {
  local name="$1"
  shift
  mkfifo "$WORK/$name.in"
  "$PROBE" "$@" --dds "$vendor" --domain "$DOMAIN" <"$WORK/$name.in" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  PIDS+=($!)
  PID_OF[$name]=$!
  exec {fd}>"$WORK/$name.in"
  FD[$name]=$fd
}
# stop NAME: closes the probe's stdin, which ends it.
stop() { eval "exec ${FD[$1]}>&-"; }
# finish NAME SECONDS: waits for the probe to end after stop; a probe that has not ended within
# SECONDS fails the test by name (a hang in a participant's teardown must not hold ctest for its
# whole timeout).
finish() {
  local deadline=$((SECONDS + $2)) pid="${PID_OF[$1]}"
  while kill -0 "$pid" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] || { show_probes; fail "probe $1 (pid $pid) did not end within $2 s of its stdin closing"; }
    sleep 0.1
  done
  wait "$pid" || true
}
# show_probes: every probe's output, named (find, not a glob: a test may run under set -f).
show_probes() {
  local f
  while read -r f; do echo "== $(basename "$f")"; cat "$f"; done < <(find "$WORK" -maxdepth 1 \( -name '*.out' -o -name '*.err' \) | sort) >&2
}
# wait_for FILE REGEX SECONDS: until a line of FILE matches (observable condition, no sleep-for-time).
wait_for() {
  local deadline=$((SECONDS + $3))
  until grep -qE "$2" "$1" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] || { show_probes; fail "timeout waiting for '$2' in $(basename "$1")"; }
    sleep 0.1
  done
}
