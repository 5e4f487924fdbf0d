#!/usr/bin/env bash
# The generated tandem_msgs package through ROS 2's own tools: msg2idl (rosidl_adapter; it also
# reads package.xml with catkin_pkg) converts every .msg, rosidl_parser parses every resulting
# .idl, and each message's members are the IDL struct's fields in order, snake_case.
set -euo pipefail
work="$(mktemp -d /tmp/tandem-ros2.XXXXXX)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tandem_msgs"
cp -r "$ROS2_PACKAGE"/package.xml "$ROS2_PACKAGE"/CMakeLists.txt "$ROS2_PACKAGE"/msg "$work/tandem_msgs/"
n=$(ls "$work"/tandem_msgs/msg/*.msg | wc -l)
[ "$n" -gt 0 ] || { echo "FAIL: no .msg in $ROS2_PACKAGE"; exit 1; }
(cd "$work/tandem_msgs" && "$ROS2_PYTHON" "$MSG2IDL" msg/*.msg >/dev/null)
"$ROS2_PYTHON" - "$work/tandem_msgs" "$TANDEM_SOURCE_DIR/idl/tandem_msgs.idl" "$TANDEM_SOURCE_DIR/idl/codegen" <<'PY'
import pathlib, re, sys
from rosidl_parser.definition import Message
from rosidl_parser.parser import parse_idl_file
from rosidl_parser.definition import IdlLocator
pkg, idl, codegen = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3]
sys.path.insert(0, codegen)
from idl_model import parse_file
model = {s.name: s for s in parse_file(idl).structs}
msgs = sorted((pkg / "msg").glob("*.msg"))
for m in msgs:
    idl_file = parse_idl_file(IdlLocator(pkg, pathlib.Path("msg") / (m.stem + ".idl")))
    [message] = idl_file.content.get_elements_of_type(Message)
    name = message.structure.namespaced_type.name
    members = [x.name for x in message.structure.members]
    want = [re.sub(r"(?<=[a-z0-9])([A-Z])", r"_\1", f.name).lower() for f in model[name].fields]
    assert members == want, f"{m.name}: members {members}, IDL fields {want}"
    print(f"{m.name}: {len(members)} members, tandem_msgs/msg/{name}")
print(f"msg2idl and rosidl_parser: {len(msgs)} messages")
PY
