# The ROS 2 bridge (kind "ros2_bridge" and `tandem ros2-bridge`): routes of tandem topics to
# ROS 2 names and types (tandem/ros2/ros2_types.hpp, generated from the IDL), over the
# transport's foreign type names; no vendor header.
add_library(tandem_ros2_bridge STATIC src/bridge.cpp src/ros2_bridge_component.cpp)
target_include_directories(tandem_ros2_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_ros2_bridge PUBLIC tandem_executors tandem_ros2_types tandem_common)
