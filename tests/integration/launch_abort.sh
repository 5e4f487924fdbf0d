#!/usr/bin/env bash
# launch_abort.sh DDS: tandem launch of deploy/per-component.json; one child is killed with
# SIGKILL while the run steps; the launcher must exit non-zero naming that process, and no
# process of the run may be left behind.
source "$(dirname "$0")/lib.sh"
dds="$1"
acquire_domain
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
  --domain "$DOMAIN" --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/launch.log" 2>&1 &
launcher=$!
PIDS+=($launcher)
for _ in $(seq 1 600); do
  rows=$(wc -l <"$WORK/runs/run/timeseries.csv" 2>/dev/null || echo 0)
  [ "$rows" -gt 60 ] && break
  sleep 0.1
done
[ "${rows:-0}" -gt 60 ] || { cat "$WORK/launch.log"; fail "the run never started stepping"; }
children=$(pgrep -P "$launcher" || true)
[ "$(echo "$children" | wc -w)" = 8 ] || fail "expected 8 children of the launcher, found: $children"
victim=$(pgrep -P "$launcher" -f -- "--process cable " || true)
[ -n "$victim" ] || fail "no child runs --process cable"
kill_expecting_launcher_failure "$victim" 15 "process cable"
grep -q "process cable was killed by signal" "$WORK/launch.log" || { cat "$WORK/launch.log"; fail "the launcher does not name the killed process"; }
for c in $children; do
  ! kill -0 "$c" 2>/dev/null || fail "child $c is left behind"
done
grep -E "launch:" "$WORK/launch.log"
grep -c "lost: no progress" "$WORK/launch.log" | xargs echo "members that named the lost member themselves:"
