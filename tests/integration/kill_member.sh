#!/usr/bin/env bash
# kill_member.sh DDS: starts every process of deploy/per-component.json by hand (tandem run
# --process P), kills one member with SIGKILL once the run is stepping, and checks that every
# other member exits non-zero within the Progress lease (2 s) + 1 s, naming the dead member,
# and that no process is left behind.
source "$(dirname "$0")/lib.sh"
dds="$1"
victim=heli2
acquire_domain
run_id=$((RANDOM * 32768 + RANDOM))
procs=(heli1 heli2 cable controller mission obstacles wind monitor)
# Each member runs under a small wrapper that writes the member's pid, then its exit status
# and exit time ($EPOCHREALTIME, no fork) the moment it exits: the times are the members'
# own, not the time this script gets round to each of them.
start_member() {
  local p="$1" rc=0
  "$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --deploy "$SRC/deploy/per-component.json" --process "$p" \
    --dds "$dds" --domain "$DOMAIN" --run-id "$run_id" --runs-dir "$WORK/runs" --name run --no-progress \
    --log-prefix "[$p] " >"$WORK/$p.log" 2>&1 &
  echo $! >"$WORK/$p.pid.tmp" && mv "$WORK/$p.pid.tmp" "$WORK/$p.pid"
  wait $! || rc=$?
  echo "$rc $EPOCHREALTIME" >"$WORK/$p.exit.tmp" && mv "$WORK/$p.exit.tmp" "$WORK/$p.exit"
}
declare -A pid_of
for p in "${procs[@]}"; do
  start_member "$p" &
  PIDS+=($!)
done
for p in "${procs[@]}"; do
  for _ in $(seq 1 100); do [ -f "$WORK/$p.pid" ] && break; sleep 0.05; done
  [ -f "$WORK/$p.pid" ] || fail "$p did not start"
  pid_of[$p]=$(cat "$WORK/$p.pid")
  PIDS+=("${pid_of[$p]}")
done
# Wait until the monitor has written samples past t = 1 s: the run is in its stepping phase.
for _ in $(seq 1 600); do
  rows=$(wc -l <"$WORK/runs/run/timeseries.csv" 2>/dev/null || echo 0)
  [ "$rows" -gt 60 ] && break
  sleep 0.1
done
[ "${rows:-0}" -gt 60 ] || { tail -n 5 "$WORK"/*.log; fail "the run never started stepping"; }
kill -9 "${pid_of[$victim]}"
t_kill=$EPOCHREALTIME
deadline_s=3.0   # lease 2 s + 1 s
# Wait up to 10 s for every other member to exit, then judge each one's own exit time.
for p in "${procs[@]}"; do
  [ "$p" = "$victim" ] && continue
  for _ in $(seq 1 100); do [ -f "$WORK/$p.exit" ] && break; sleep 0.1; done
  [ -f "$WORK/$p.exit" ] || fail "$p is still running 10 s after the kill"
done
worst=0
for p in "${procs[@]}"; do
  [ "$p" = "$victim" ] && continue
  read -r rc t_exit <"$WORK/$p.exit"
  [ "$rc" -ne 0 ] || fail "$p exited 0 after $victim was killed"
  grep -q "$victim" "$WORK/$p.log" || { cat "$WORK/$p.log"; fail "$p's error does not name $victim"; }
  after=$(awk -v a="$t_exit" -v b="$t_kill" 'BEGIN { printf "%.2f", a - b }')
  worst=$(awk -v a="$after" -v w="$worst" 'BEGIN { print (a > w ? a : w) }')
  echo "$p: exit $rc after ${after} s: $(grep -m1 -E 'aborted|error' "$WORK/$p.log")"
done
awk -v w="$worst" -v d="$deadline_s" 'BEGIN { exit !(w <= d) }' || fail "the last member exited ${worst} s after the kill (limit ${deadline_s} s)"
for p in "${procs[@]}"; do
  ! kill -0 "${pid_of[$p]}" 2>/dev/null || fail "process $p is left behind"
done
echo "all members aborted naming $victim within ${worst} s"
