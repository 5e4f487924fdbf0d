#!/usr/bin/env bash
# view_page.sh DDS: tandem's live page (components/view/page, served by tandem view) in headless
# Chromium during a lock-step run of figure-eight.json (one process; stopped after the check): no console error, no
# request outside the view server, the status line shows the simulated time, and the 3D canvas
# and the plots change between two screenshots 1 s apart (page_check.mjs). The screenshots stay in
# the build tree (tests/view/page-*.png).
source "$(dirname "$0")/../integration/lib.sh"
source "$(dirname "$0")/view_lib.sh"
dds="$1"
[ -d "$SRC/tests/view/node_modules/playwright-core" ] || { echo "SKIPPED: npm ci in tests/view first"; exit 77; }
[ -f "$SRC/components/view/page/node_modules/three/build/three.module.js" ] || { echo "SKIPPED: npm ci in components/view/page first"; exit 77; }
acquire_domain
serve_view "$WORK/view.txt" view --dds "$dds" --domain "$DOMAIN" --port 0
grep -q "live page on http://127.0.0.1:$port/" "$WORK/view.txt" || { cat "$WORK/view.txt"; fail "no live page served"; }
mkdir -p "$WORK/shots"
node "$SRC/tests/view/page_check.mjs" "http://127.0.0.1:$port/" "$WORK/shots" >"$WORK/page.txt" 2>&1 &
page_pid=$!
PIDS+=($page_pid)
for _ in $(seq 1500); do
  [ -e "$WORK/shots/connected" ] && break
  kill -0 "$page_pid" 2>/dev/null || break
  sleep 0.1
done
[ -e "$WORK/shots/connected" ] || { cat "$WORK/page.txt"; fail "the page did not connect"; }
# A run longer than the check (60 s simulated); it is stopped once the page check is done.
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --dds "$dds" --domain "$DOMAIN" --duration-s 60 \
  --runs-dir "$WORK/runs" --name run --no-progress >"$WORK/run.txt" 2>&1 &
run_pid=$!
PIDS+=($run_pid)
rc=0
wait "$page_pid" || rc=$?
kill -TERM "$run_pid" 2>/dev/null || true
wait "$run_pid" 2>/dev/null || true
cat "$WORK/page.txt"
mkdir -p "$TANDEM_BINARY_DIR/tests/view"
for f in "$WORK"/shots/*.png; do cp "$f" "$TANDEM_BINARY_DIR/tests/view/page-$(basename "$f")"; done
kill -TERM "$view_pid"
wait "$view_pid" || true
cat "$WORK/view.txt"
[ "$rc" = 0 ] || fail "the page check failed"
echo "view_page: OK (screenshots: $TANDEM_BINARY_DIR/tests/view/page-*.png)"
