#!/usr/bin/env bash
# record_validate.sh HOW DEPLOY DDS [SECONDS]: a lock-step run of figure-eight.json with
# --record (HOW = run | launch), whose file must pass the official npm readers' checks: every
# message decoded with the file's schemas, and the decoded payload and vehicle positions equal
# to timeseries.csv, one Progress digest per step and component equal to digests/*.u64. The
# run itself fails if any producer's count per topic and key differs from the recording.
source "$(dirname "$0")/../integration/lib.sh"
how="$1" deploy="$2" dds="$3" seconds="${4:-3}"
acquire_domain
if [ "$how" = launch ]; then where=("$SRC/deploy/$deploy"); else where=(--deploy "$SRC/deploy/$deploy"); fi
"$TANDEM" "$how" "${where[@]}" --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" \
  --domain "$DOMAIN" --duration-s "$seconds" --runs-dir "$WORK/runs" --name run --no-progress --record >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "run failed"; }
grep -E "recorded|recording complete" "$WORK/out.txt"
f="$WORK/runs/run/run.mcap"
[ -s "$f" ] || fail "no run.mcap"
[ ! -e "$f.active" ] || fail "run.mcap.active left behind"
"$TANDEM" info "$f" >"$WORK/info.txt" || { cat "$WORK/info.txt"; fail "tandem info failed"; }
grep -E "^messages|^chunks" "$WORK/info.txt"
node "$SRC/tests/mcap/validate.mjs" "$f" --run-dir "$WORK/runs/run" || fail "validate.mjs rejected the recording"
