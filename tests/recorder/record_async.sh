#!/usr/bin/env bash
# record_async.sh DDS: an asynchronous run of figure-eight.json, one process per component, with
# --record. Nothing holds an async writer for the recorder, so the run reports what its file
# lacks instead of failing; the test wants at least 99 % of the samples the producers wrote
# (before the recorder's async readers ran deep, depth 1 lost 2-4 % of every 1 kHz stream and
# the launch failed with RECORDING INCOMPLETE), and a file the npm readers accept.
source "$(dirname "$0")/../integration/lib.sh"
dds="$1"
acquire_domain
raise_priority
"$TANDEM" launch "$SRC/deploy/per-component.json" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
  --domain "$DOMAIN" --mode async --rtf 1 --duration-s 5 --runs-dir "$WORK/runs" --name run --no-progress --record \
  >"$WORK/out.txt" 2>&1 || { cat "$WORK/out.txt"; fail "the recorded async run failed"; }
grep -E "^launch: (async recording|recording complete|recorded)" "$WORK/out.txt" | tail -3
if ! grep -q "^launch: recording complete" "$WORK/out.txt"; then
  line=$(grep -E "^launch: async recording: [0-9]+ of the [0-9]+ samples" "$WORK/out.txt") ||
    { cat "$WORK/out.txt"; fail "neither a complete recording nor the async share was reported"; }
  read -r got wrote < <(echo "$line" | sed -E 's/.*: ([0-9]+) of the ([0-9]+) samples.*/\1 \2/')
  [ "$wrote" -gt 30000 ] || fail "the producers wrote only $wrote samples in 5 s"
  [ $((got * 100)) -ge $((wrote * 99)) ] || fail "the recording holds $got of $wrote samples, under 99 %"
fi
f="$WORK/runs/run/run.mcap"
[ -s "$f" ] && [ ! -e "$f.active" ] || fail "run.mcap missing or not closed"
node "$SRC/tests/mcap/validate.mjs" "$f" --min-messages 30000 || fail "validate.mjs rejected the async recording"
