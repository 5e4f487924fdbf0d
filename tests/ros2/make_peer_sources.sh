#!/usr/bin/env bash
# make_peer_sources.sh PYTHON MSG2IDL PACKAGE_DIR OUT_DIR
# The independent ROS 2 peers' sources, from ROS 2's own tools only: msg2idl (rosidl_adapter)
# turns the generated package's .msg files into ROS 2 IDL (OUT_DIR/idl/tandem_msgs/msg/*.idl),
# fastddsgen -typeros2 makes the Fast DDS peer's types of it (OUT_DIR/fastddsgen), and
# ros_idl_to_dds.py renames it to rmw's DDS names for Cyclone's idlc (OUT_DIR/tandem_msgs_ros2.idl).
set -euo pipefail
python="$1" msg2idl="$2" pkg="$3" out="$4"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out/idl" "$out/fastddsgen.tmp"
mkdir -p "$out/idl/tandem_msgs/msg" "$out/fastddsgen.tmp"
cp "$pkg"/package.xml "$out/idl/tandem_msgs/"
cp "$pkg"/msg/*.msg "$out/idl/tandem_msgs/msg/"
(cd "$out/idl/tandem_msgs" && "$python" "$msg2idl" msg/*.msg >/dev/null)
rm "$out"/idl/tandem_msgs/msg/*.msg
(cd "$out/fastddsgen.tmp" && fastddsgen -typeros2 -replace -I "$out/idl" -d . \
   "$out"/idl/tandem_msgs/msg/{VehicleState,PayloadState,ObstacleTrackSet}.idl >/dev/null)
rm -rf "$out/fastddsgen" && mv "$out/fastddsgen.tmp" "$out/fastddsgen"
"$python" "$here/ros_idl_to_dds.py" "$out/tandem_msgs_ros2.idl.tmp" "$out"/idl/tandem_msgs/msg/*.idl
if ! cmp -s "$out/tandem_msgs_ros2.idl.tmp" "$out/tandem_msgs_ros2.idl" 2>/dev/null; then
  mv "$out/tandem_msgs_ros2.idl.tmp" "$out/tandem_msgs_ros2.idl"
else
  rm "$out/tandem_msgs_ros2.idl.tmp"
fi
