#!/usr/bin/env bash
# The full wind sweep (scenarios/wind-sweep.json, 22 runs of 240 s: soak) gives the table and
# the knees docs/wind-sweep.md shows, to the digits the document prints: every row's RMS (3-D,
# x, y, z) and d range, and each series' knee. The document may be in the earlier engine's
# layout (series | wind km/h | m/s | RMS | x | y | z | d | wall) or in this engine's (the
# campaign's parameters and measures). CAMPAIGN_DIR=DIR compares a results directory of an
# earlier `tandem campaign scenarios/wind-sweep.json --out DIR` instead of running it.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
dir="${CAMPAIGN_DIR:-}"
if [ -z "$dir" ]; then
  dir="$WORK/wind-sweep"
  "$TANDEM" campaign "$SRC/scenarios/wind-sweep.json" --out "$dir" --no-progress > "$WORK/out.txt" 2> "$WORK/err.txt" \
    || { tail -20 "$WORK/err.txt"; fail "the wind sweep failed"; }
fi
python3 - "$dir/campaign.json" "$SRC/docs/wind-sweep.md" <<'PY' || fail "the wind sweep differs from docs/wind-sweep.md"
import json, re, sys
j = json.load(open(sys.argv[1]))
doc = open(sys.argv[2]).read().splitlines()
labels = {1.5: "payload 1.5 kg (Table 1)", 3.0: "payload 3.0 kg"}
got = {}
for p in j["points"]:
    assert p["completed"], p
    m = p["measures"]
    key = (labels[p["parameters"]["payload_kg"]], float(p["parameters"]["wind_km_h"]))
    got[key] = ["%.3f" % m["rms_m"], "%.3f" % m["rms_x_m"], "%.3f" % m["rms_y_m"], "%.3f" % m["rms_z_m"],
                "%.2f" % m["d_min_m"], "%.2f" % m["d_max_m"]]
rows = 0
for line in doc:
    c = [x.strip() for x in line.strip().strip("|").split("|")]
    if not line.startswith("| payload ") or len(c) < 8:
        continue
    if re.fullmatch(r"[0-9.]+ \.\. [0-9.]+", c[7]):  # series | km/h | m/s | rms | x | y | z | d | wall
        want = [c[3], c[4], c[5], c[6]] + c[7].split(" .. ")
    else:  # payload | wind | x | y | z | rms | d_min | d_max
        want = [c[5], c[2], c[3], c[4], c[6], c[7]]
    key = (c[0], float(c[1]))
    assert got.get(key) == want, f"{key}: docs {want}, campaign {got.get(key)}"
    rows += 1
assert rows == len(got) == 22, f"{rows} rows in the document, {len(got)} points"
knees_doc = [float(x) for x in re.findall(r"knee at ([0-9.]+) km/h", "\n".join(doc))]
knees = ["%.1f" % k["at"] for k in j["knee"]["series"]]
assert ["%.1f" % k for k in knees_doc] == knees, f"knees: docs {knees_doc}, campaign {knees}"
print(f"22 rows and the knees {knees} equal docs/wind-sweep.md")
PY
echo "PASS: the wind sweep equals docs/wind-sweep.md"
