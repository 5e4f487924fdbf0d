#!/usr/bin/env bash
# record_signal.sh DDS SIGNAL: the standalone `tandem record` beside an asynchronous run (log
# time = reception time) ends its file cleanly on SIGNAL (INT or TERM): renamed from .active,
# readable by the npm readers, every message decoded, log times within the run's wall time.
source "$(dirname "$0")/../integration/lib.sh"
dds="$1" sig="$2"
acquire_domain
"$TANDEM" record --dds "$dds" --domain "$DOMAIN" --mode async -o "$WORK/bus.mcap" >"$WORK/rec.txt" 2>&1 &
rec=$!
PIDS+=("$rec")
sleep 2  # discovery: the async profiles are volatile, so what is sent before the match is lost
t0=$(date +%s%N)
"$TANDEM" run --deploy "$SRC/deploy/single-process.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" --mode async --rtf 1 \
  --duration-s 5 --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/run.txt" 2>&1 || { cat "$WORK/run.txt"; fail "run failed"; }
t1=$(date +%s%N)
kill -"$sig" "$rec"
wait "$rec" || { cat "$WORK/rec.txt"; fail "record exited non-zero after SIG$sig"; }
cat "$WORK/rec.txt"
[ -s "$WORK/bus.mcap" ] && [ ! -e "$WORK/bus.mcap.active" ] || fail "file not closed and renamed after SIG$sig"
"$TANDEM" info "$WORK/bus.mcap" >"$WORK/info.txt" || fail "tandem info failed"
range=$(sed -n 's/^time range:  \([0-9]*\) \.\. \([0-9]*\) ns.*/\1 \2/p' "$WORK/info.txt")
read -r first last <<<"$range"
[ "$first" -ge "$t0" ] && [ "$last" -le "$t1" ] || fail "log times $first..$last outside the run's wall time $t0..$t1"
grep -q "stopped_by" "$WORK/info.txt" || fail "no recording_stats metadata"
node "$SRC/tests/mcap/validate.mjs" "$WORK/bus.mcap" --min-messages 1000 || fail "validate.mjs rejected the file"
