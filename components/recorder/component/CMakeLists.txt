# The recorder shell: taps the transport's raw samples into the MCAP core. Also used by the
# `tandem record` verb (raw_recorder.hpp).
add_library(tandem_recorder_component STATIC
  src/raw_recorder.cpp
  src/recorder_component.cpp)
target_include_directories(tandem_recorder_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_recorder_component PUBLIC tandem_recorder_core tandem_executors tandem_transport)
target_link_libraries(tandem_recorder_component PRIVATE tandem_ros2_types)  # --ros2: ROS 2 names and schemas
