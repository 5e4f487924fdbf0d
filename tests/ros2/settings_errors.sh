#!/usr/bin/env bash
# A bridge's bad settings and a bridge on the local transport fail the run with a message naming
# the JSON path or the reason: a velocity command as input (never offered), an unknown topic, an
# unknown key; the local transport (no network) refuses the ROS 2 topics.
source "$TANDEM_SOURCE_DIR/tests/integration/lib.sh"
acquire_domain
expect_error() {  # SETTINGS_JSON VENDOR TEXT
  python3 - "$SRC/deploy/single-process-ros2.json" "$WORK/d.json" "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
[b] = [c for c in d["components"] if c["kind"] == "ros2_bridge"]
b["settings"] = json.loads(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"))
PY
  if "$TANDEM" run --scenario "$SRC/scenarios/figure-eight.json" --deploy "$WORK/d.json" --dds "$2" --domain "$DOMAIN" \
       --duration-s 0.2 --runs-dir "$WORK/runs" --name bad --no-progress >"$WORK/out.txt" 2>&1; then
    cat "$WORK/out.txt"; fail "settings $1 on $2: the run succeeded"
  fi
  grep -F -- "$3" "$WORK/out.txt" || { cat "$WORK/out.txt"; fail "settings $1 on $2: no '$3'"; }
}
expect_error '{"inputs": ["velocity_command"]}' cyclonedds "settings.inputs[0]: 'velocity_command' is not offered"
expect_error '{"topics": ["tandem/nope"]}' cyclonedds "settings.topics[0]: 'tandem/nope' is not a topic of idl/topics.json"
expect_error '{"qos": "best"}' cyclonedds "settings.qos: must be"
expect_error '{"rate": 5}' cyclonedds "settings.rate: unknown key"
expect_error '{}' local "the local transport has no network"
echo "every bad setting named"
