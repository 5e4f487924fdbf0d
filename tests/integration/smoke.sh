#!/usr/bin/env bash
# smoke.sh SCENARIO DURATION MODE DDS [DEPLOY]: a run that must complete and write its outputs.
source "$(dirname "$0")/lib.sh"
scenario="$1" duration="$2" mode="$3" dds="$4" deploy="${5:-single-process.json}"
acquire_domain
"$TANDEM" run --scenario "$SRC/scenarios/$scenario" --deploy "$SRC/deploy/$deploy" --dds "$dds" --mode "$mode" \
  --domain "$DOMAIN" --duration-s "$duration" --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/out.txt" 2>&1 ||
  { cat "$WORK/out.txt"; fail "run failed"; }
for f in effective-config.json timeseries.csv summary.json; do
  [ -s "$WORK/runs/run/$f" ] || fail "no $f"
done
rows=$(($(wc -l <"$WORK/runs/run/timeseries.csv") - 1))
# 60 samples per simulated second; async runs may lose the first few to start-up.
min_rows=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 60 * 0.9 }')
[ "$rows" -ge "$min_rows" ] || fail "timeseries.csv has $rows rows, expected at least $min_rows"
grep -q '"exit": "done"' "$WORK/runs/run/summary.json" || fail "summary does not say done"
if grep -E -q 'nan|inf' "$WORK/runs/run/timeseries.csv"; then fail "NaN or Inf in timeseries.csv"; fi
grep -E "done:" "$WORK/out.txt"
echo "rows: $rows"
