#!/usr/bin/env bash
# docs/ros2.md holds the mapping table exactly as idl/codegen/gen_ros2.py prints it.
set -euo pipefail
src="$TANDEM_SOURCE_DIR"
table="$("$ROS2_PYTHON" "$src/idl/codegen/gen_ros2.py" mapping "$src/idl/tandem_msgs.idl" "$src/idl/topics.json")"
"$ROS2_PYTHON" - "$src/docs/ros2.md" "$table" <<'PY'
import sys
doc, table = open(sys.argv[1], encoding="utf-8").read(), sys.argv[2].strip()
if table not in doc:
    sys.exit("FAIL: docs/ros2.md does not hold the mapping table gen_ros2.py prints:\n" + table)
print(f"docs/ros2.md holds the generated mapping ({len(table.splitlines()) - 2} rows)")
PY
