#!/usr/bin/env bash
# A short real run (figure-eight, 30 s, one process on Cyclone DDS in a test domain of its own),
# its recording through `tandem report`, and the page in headless Chromium: no console error,
# every figure drawn (components/report/test/browser_check.mjs), a screenshot. Then the same
# check on a page with its plotting library removed must fail (the check can fail).
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
acquire_domain
cd "$SRC"
if ! "$TANDEM" run --help | grep -q -- "--record"; then
  # A build without the recorder leaves no run.mcap: say so, and skip.
  echo "SKIP: tandem run has no --record in this build (no recorder)"
  exit 77
fi
rec="$WORK/runs/short/run.mcap"
"$TANDEM" run --scenario scenarios/figure-eight.json --duration-s 30 --dds cyclonedds --domain "$DOMAIN" \
  --runs-dir "$WORK/runs" --name short --record "$rec" --no-progress --no-digests > "$WORK/run.log" 2>&1 \
  || { tail -20 "$WORK/run.log"; fail "the run failed"; }
[ -s "$rec" ] || fail "the run wrote no $rec"
"$TANDEM" report "$rec" -o "$WORK/report" --at 0,10,20,30 || fail "tandem report failed"
for f in index.html plotly.min.js metrics.json REPRODUCTION.md fig7.png fig8.png fig9.png fig10.png; do
  [ -s "$WORK/report/$f" ] || fail "report has no $f"
done
node "$SRC/components/report/test/browser_check.mjs" "$WORK/report" || fail "browser check of the report"
# The screenshot outlives the test's work directory, in the build tree.
cp "$WORK/report/screenshot.png" "$TANDEM_BINARY_DIR/tests/report/report-screenshot.png"
echo "screenshot: $TANDEM_BINARY_DIR/tests/report/report-screenshot.png"
# The check must be able to fail: without plotly.min.js the page throws and draws nothing.
cp -r "$WORK/report" "$WORK/broken" && rm "$WORK/broken/plotly.min.js"
if node "$SRC/components/report/test/browser_check.mjs" "$WORK/broken" > "$WORK/broken.log" 2>&1; then
  cat "$WORK/broken.log"; fail "the browser check passed a page without its plotting library"
fi
grep -q "console:" "$WORK/broken.log" || { cat "$WORK/broken.log"; fail "the broken page's failure was not a console error"; }
echo "PASS: report of a 30 s recording renders in Chromium; the broken page fails the check"
