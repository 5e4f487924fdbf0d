# Shared helpers of the integration tests (sourced). Every test runs real processes of the
# tandem executable on loopback, in a DDS domain no concurrently running test uses.
set -euo pipefail

TANDEM="${TANDEM:?set by ctest: path of the tandem executable}"
SRC="${TANDEM_SOURCE_DIR:?set by ctest}"
WORK="$(mktemp -d /tmp/tandem-it.XXXXXX)"
PIDS=()
CLEANUP_HOOKS=()

# add_cleanup FUNCTION: FUNCTION runs at exit, after the processes in PIDS are killed.
add_cleanup() { CLEANUP_HOOKS+=("$1"); }

cleanup() {
  for p in "${PIDS[@]:-}"; do
    [ -n "$p" ] && kill -9 "$p" 2>/dev/null || true
  done
  for h in "${CLEANUP_HOOKS[@]:-}"; do
    [ -n "$h" ] && "$h" || true
  done
  rm -rf "$WORK"
}
trap cleanup EXIT

source "$(dirname "${BASH_SOURCE[0]}")/../support/test_domain.sh"

# raise_priority: an async (wall-clock paced) run is a real-time program: at 1 kHz its processes
# must get the CPU when their step is due, which a deployment arranges with a real-time
# scheduling policy. On a machine loaded by other work the test arranges it the same way: this
# shell and every process it starts from now on run under SCHED_RR, priority 10: nice does not
# help, since autogroups make it count only within a session (the wake-up latencies under each
# policy, measured with tests/integration/wakeup_latency.py, are in docs/performance.md).
# Without the privilege (root or CAP_SYS_NICE) the test runs at normal priority and says so.
# TANDEM_IT_NORMAL_PRIORITY=1 skips it (to measure what the priority changes).
raise_priority() {
  if [ -n "${TANDEM_IT_NORMAL_PRIORITY:-}" ]; then
    echo "priority: normal (TANDEM_IT_NORMAL_PRIORITY is set)"
  elif chrt -r -p 10 $$ >/dev/null 2>&1; then
    echo "priority: the test and its processes run under SCHED_RR 10 (async runs are real-time programs)"
  else
    echo "priority: could not set SCHED_RR (needs root or CAP_SYS_NICE): normal priority"
  fi
}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# bounded SECONDS COMMAND...: runs COMMAND; if it has not ended after SECONDS, prints every
# thread's backtrace of it and of every process below it (gdb attaches to each, when present),
# kills them and returns 124. A hang then fails the test with the stacks that show where,
# long before ctest's own timeout kills it without a word.
bounded() {
  local limit="$1" start pid
  shift
  "$@" &
  pid=$!
  start=$SECONDS
  while kill -0 "$pid" 2>/dev/null; do
    if ((SECONDS - start >= limit)); then
      echo "HUNG: still running after $limit s: $*" >&2
      local tree=("$pid") i=0
      while ((i < ${#tree[@]})); do
        local c
        for c in $(pgrep -P "${tree[$i]}" || true); do tree+=("$c"); done
        i=$((i + 1))
      done
      for c in "${tree[@]}"; do
        echo "--- process $c: $(tr '\0' ' ' <"/proc/$c/cmdline" 2>/dev/null | cut -c1-200)" >&2
        if command -v gdb >/dev/null; then
          timeout 60 gdb -p "$c" -batch -nx -ex "set pagination off" -ex "thread apply all bt" 2>/dev/null |
            grep -E '^(Thread |#)' >&2 || true
        fi
      done
      for c in "${tree[@]}"; do kill -9 "$c" 2>/dev/null || true; done
      wait "$pid" 2>/dev/null || true
      return 124
    fi
    sleep 1
  done
  wait "$pid"
}

# wait_for_line FILE PATTERN SECONDS: waits until FILE holds a line matching PATTERN (grep -E);
# fails the test naming both when it has not after SECONDS.
wait_for_line() {
  local file="$1" pattern="$2" limit="$3" start=$SECONDS
  until grep -qE "$pattern" "$file" 2>/dev/null; do
    ((SECONDS - start < limit)) || { cat "$file" 2>/dev/null; fail "no line '$pattern' in $file within $limit s"; }
    sleep 0.1
  done
}

# kill_expecting_launcher_failure PID SECONDS WHAT: SIGKILLs PID (WHAT names it in messages);
# the launcher ($launcher, started by the test) must then exit within SECONDS, and not with 0.
kill_expecting_launcher_failure() {
  local victim="$1" limit="$2" what="$3" rc=0 i
  kill -9 "$victim"
  for i in $(seq 1 $((limit * 10))); do kill -0 "$launcher" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$launcher" 2>/dev/null && fail "the launcher still runs $limit s after $what was killed"
  wait "$launcher" || rc=$?
  [ "$rc" -ne 0 ] || fail "the launcher exited 0 after $what was killed"
}

# compare_digests DIR_A DIR_B: every component's per-step digest stream must be identical.
compare_digests() {
  local a="$1" b="$2" n=0
  for f in "$a"/digests/*.u64; do
    local name
    name=$(basename "$f")
    [ -f "$b/digests/$name" ] || fail "$b has no digest stream $name"
    local sa sb
    sa=$(stat -c %s "$f")
    sb=$(stat -c %s "$b/digests/$name")
    [ "$sa" -gt 0 ] || fail "$f is empty"
    [ "$sa" = "$sb" ] || fail "$name: $((sa / 8)) steps in $a, $((sb / 8)) in $b"
    if ! cmp -s "$f" "$b/digests/$name"; then
      local off
      off=$(cmp "$f" "$b/digests/$name" | awk '{print $5}' | tr -d ,)
      fail "$name: digests differ first at step $(((off - 1) / 8))"
    fi
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] || fail "no digest streams in $a"
  echo "digests equal: $n components, $((sa / 8)) steps each"
}
