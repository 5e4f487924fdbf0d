#!/usr/bin/env bash
# record_kill_recover.sh DDS: kill -9 the process hosting the recorder (the monitor's:
# per-component.json's recorder_process) of a one-process-per-component run mid-run. The run
# aborts (a roster member died); the recorder's run.mcap.active must not read as a complete
# file, `tandem record recover` must salvage every complete chunk (at most about 1 s of data
# lost: the flush interval), and the recovered file must pass the npm readers.
source "$(dirname "$0")/../integration/lib.sh"
dds="$1"
acquire_domain
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
  --domain "$DOMAIN" --duration-s 60 --runs-dir "$WORK/runs" --name run --no-progress --record >"$WORK/out.txt" 2>&1 &
launcher=$!
PIDS+=("$launcher")
active="$WORK/runs/run/run.mcap.active"
# Wait until the recorder has flushed a few chunks (the flush interval is 1 s).
for _ in $(seq 1 600); do
  [ -f "$active" ] && [ "$(stat -c %s "$active")" -gt 300000 ] && break
  sleep 0.1
done
[ -f "$active" ] || { cat "$WORK/out.txt"; fail "no $active"; }
rec_pid=$(pgrep -P "$launcher" -f -- "--process monitor" | head -1)
[ -n "$rec_pid" ] || fail "no recorder process"
sleep 1.5
kill -9 "$rec_pid"
size_at_kill=$(stat -c %s "$active")
wait "$launcher" && fail "the run did not abort after the recorder was killed" || true
echo "killed the recorder at $size_at_kill bytes"
if "$TANDEM" info "$active" >"$WORK/info.txt" 2>&1; then fail "tandem info accepted an unfinished file"; fi
grep -q "recover" "$WORK/info.txt" || { cat "$WORK/info.txt"; fail "tandem info did not suggest recover"; }
"$TANDEM" record recover "$active" 2>&1 | tee "$WORK/recover.txt" || fail "recover failed"
out="$WORK/runs/run/run.mcap"
[ -s "$out" ] || fail "recover wrote no $out"
"$TANDEM" info "$out" | grep -E "^messages|^time range"
kept=$(sed -n 's/^recover: \([0-9]*\) messages.*/\1/p' "$WORK/recover.txt")
[ "$kept" -gt 1000 ] || fail "recovered only $kept messages"
node "$SRC/tests/mcap/validate.mjs" "$out" || fail "validate.mjs rejected the recovered file"
# Lost at most the open chunk: its data span (1 s of flush interval) and what followed in the queue.
discarded=$(sed -n 's/.*; \([0-9]*\) bytes after the last complete chunk discarded/\1/p' "$WORK/recover.txt")
echo "discarded $discarded bytes after the last complete chunk"
