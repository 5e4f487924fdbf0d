#!/usr/bin/env bash
# secure_tools.sh VENDOR: `tandem inject --secure` and `tandem record --secure` in a secured
# asynchronous run (scenarios/figure-eight-external.json, one process), all on VENDOR.
#   - `tandem record --secure DIR` (the recorder identity) records the run: the file validates
#     with the npm readers and holds the run's vehicle states and the injected track sets;
#   - `tandem inject --secure DIR --identity ext1` (an obstacle source made by security init)
#     moves an obstacle (source 7) onto the payload's path: the run detects it;
#   - a missing identity is an error naming the missing file, for both verbs.
source "$(dirname "$0")/../integration/lib.sh"
vendor="$1"
acquire_domain
pki="$WORK/pki"
"$TANDEM" security init "$pki" --deploy "$SRC/deploy/single-process.json" --obstacle-source ext1 >/dev/null ||
  fail "security init"

# Missing identities: clear errors naming the file, before anything joins the domain.
if "$TANDEM" inject --secure "$pki" --identity nosuch --pattern --dds "$vendor" --domain "$DOMAIN" --for-s 1 \
  >"$WORK/e1.txt" 2>&1; then fail "inject with a missing identity succeeded"; fi
grep -q "nosuch\.[a-z]*\.cert\.pem: missing" "$WORK/e1.txt" || { cat "$WORK/e1.txt"; fail "inject: no error naming the file"; }
if "$TANDEM" inject --secure "$pki" --pattern --dds "$vendor" --domain "$DOMAIN" --for-s 1 >"$WORK/e2.txt" 2>&1; then
  fail "inject --secure without --identity succeeded"
fi
grep -q -- "--identity" "$WORK/e2.txt" || { cat "$WORK/e2.txt"; fail "inject: no error naming --identity"; }
cp -r "$pki" "$WORK/norec" && rm "$WORK"/norec/tandem-recorder.*
if "$TANDEM" record --secure "$WORK/norec" --dds "$vendor" --domain "$DOMAIN" --duration-s 1 -o "$WORK/x.mcap" \
  >"$WORK/e3.txt" 2>&1; then fail "record with a missing identity succeeded"; fi
grep -q "tandem-recorder\.[a-z]*\.cert\.pem: missing" "$WORK/e3.txt" || { cat "$WORK/e3.txt"; fail "record: no error naming the file"; }
mkdir "$WORK/empty"
if "$TANDEM" record --secure "$WORK/empty" --dds "$vendor" --domain "$DOMAIN" --duration-s 1 -o "$WORK/x.mcap" \
  >"$WORK/e5.txt" 2>&1; then fail "record with an empty directory succeeded"; fi
grep -q "empty/ca\.cert\.pem: missing" "$WORK/e5.txt" || { cat "$WORK/e5.txt"; fail "record: no error naming the CA file"; }
# An identity whose permissions are not an obstacle source's is refused by name.
if "$TANDEM" inject --secure "$pki" --identity tandem-recorder --pattern --dds "$vendor" --domain "$DOMAIN" --for-s 1 \
  >"$WORK/e4.txt" 2>&1; then fail "inject with the recorder's identity succeeded"; fi
grep -q "tandem-recorder\.[a-z]*\.permissions\.p7s" "$WORK/e4.txt" || { cat "$WORK/e4.txt"; fail "inject: no error naming the permissions"; }
echo "errors: $(head -c 200 "$WORK/e1.txt") | $(head -c 200 "$WORK/e3.txt")"

"$TANDEM" record --secure "$pki" --dds "$vendor" --domain "$DOMAIN" --mode async -o "$WORK/bus.mcap" >"$WORK/rec.txt" 2>&1 &
rec=$!
PIDS+=("$rec")
# The obstacle of tests/integration/external_client.sh: (6, 12, 4) to (6, 4, 4) in 6 s, then held.
( "$TANDEM" inject --secure "$pki" --identity ext1 --pattern --dds "$vendor" --domain "$DOMAIN" --source-id 7 \
    --track-id 1 --position 6,12,4 --velocity 0,-1.3333333,0 --rate-hz 20 --for-s 6 --valid-s 0.5 --sets \
    --wait-for-reader-s 60 &&
  "$TANDEM" inject --secure "$pki" --identity ext1 --pattern --dds "$vendor" --domain "$DOMAIN" --source-id 7 \
    --track-id 1 --position 6,4,4 --velocity 0,0,0 --rate-hz 20 --for-s 10 --valid-s 0.5 --sets ) >"$WORK/inject.txt" 2>&1 &
inj=$!
PIDS+=("$inj")
"$TANDEM" run --scenario "$SRC/scenarios/figure-eight-external.json" --dds "$vendor" --mode async --rtf 1 \
  --deploy "$SRC/deploy/single-process.json" --domain "$DOMAIN" --duration-s 16 --secure "$pki" --runs-dir "$WORK/runs" \
  --name run --no-progress >"$WORK/run.txt" 2>&1 || { cat "$WORK/run.txt" "$WORK/inject.txt"; fail "secured async run failed"; }
wait "$inj" || { cat "$WORK/inject.txt"; fail "the secured inject failed"; }
cat "$WORK/inject.txt"
kill -INT "$rec"
wait "$rec" || { cat "$WORK/rec.txt"; fail "the secured record exited non-zero"; }
cat "$WORK/rec.txt"

python3 - "$WORK" <<'PY' || fail "no detection of the injected obstacle"
import json, sys
s = json.load(open(f"{sys.argv[1]}/runs/run/summary.json"))
det = [d for d in s["obstacle_detections"] if d["source_id"] == 7]
print("detections of source 7 (injected with identity ext1):", json.dumps(det))
assert det, f"no detection of source 7: {s['obstacle_detections']}"
print("rejected by cause:", s["obstacle_tracks"]["rejected_by_cause"])
PY

[ -s "$WORK/bus.mcap" ] && [ ! -e "$WORK/bus.mcap.active" ] || fail "the recording was not closed"
"$TANDEM" info "$WORK/bus.mcap" >"$WORK/info.txt" || fail "tandem info failed"
grep -E '^ *tandem/' "$WORK/info.txt" | head -20
node "$SRC/tests/mcap/validate.mjs" "$WORK/bus.mcap" --min-messages 1000 || fail "validate.mjs rejected the secured recording"
python3 - "$WORK/info.txt" <<'PY' || fail "the secured recording lacks the run's samples"
import re, sys
text = open(sys.argv[1]).read()
def n(topic):
    m = re.search(r"^\s*" + re.escape(topic) + r"\s+(\d+)", text, re.M)
    return int(m.group(1)) if m else 0
vs, tr = n("tandem/vehicle_state"), n("tandem/obstacle_tracks")
written = 2 * 16 * 1000  # two vehicles, 16 s at 1 kHz
print(f"secured recording: {vs} vehicle states ({100 * vs / written:.1f} % of {written}), {tr} obstacle track sets")
# Best effort: a loaded machine may lose some, but the recorder must not fall behind for good
# (before its readers ran deep and without lifespan it kept 85 to 25,080 on Fast DDS).
assert vs >= written // 2, f"{vs} vehicle states, fewer than half of {written}"
assert tr > 0, "no obstacle track set"
PY
