# ROS 2 without ROS 2 (Debian 12 does not package it): the generated tandem_msgs checked with
# ROS 2's own IDL tools, and independent peers built from what those tools make of it
# (make_peer_sources.sh: msg2idl, then fastddsgen -typeros2 and Cyclone's idlc), linked to one
# vendor's library each and to nothing of tandem. Label "ros2".
find_program(TANDEM_ROS2_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # rosidl is in Debian's python
find_program(TANDEM_MSG2IDL msg2idl.py PATHS /usr/libexec/rosidl NO_DEFAULT_PATH)
find_program(TANDEM_FASTDDSGEN fastddsgen)
find_program(TANDEM_NODE node)
if(NOT TANDEM_ROS2_PYTHON OR NOT TANDEM_MSG2IDL)
  message(WARNING "ROS 2's msg2idl not found (Debian: rosidl-tools python3-rosidl): the ros2 tests are not registered")
  return()
endif()
set(r2_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(r2_env "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR};ROS2_PYTHON=${TANDEM_ROS2_PYTHON};MSG2IDL=${TANDEM_MSG2IDL};ROS2_PACKAGE=${TANDEM_ROS2_PACKAGE_DIR}")

# Every generated .msg through msg2idl, every resulting .idl through rosidl's parser.
add_test(NAME ros2.msg2idl COMMAND ${r2_dir}/msg2idl_check.sh)
set_tests_properties(ros2.msg2idl PROPERTIES ENVIRONMENT "${r2_env}" TIMEOUT 60 LABELS "ros2")

# docs/ros2.md's mapping table is the generator's output.
add_test(NAME ros2.docs_mapping COMMAND ${r2_dir}/docs_mapping_check.sh)
set_tests_properties(ros2.docs_mapping PROPERTIES ENVIRONMENT "${r2_env}" TIMEOUT 30 LABELS "ros2")

if(NOT TANDEM_FASTDDSGEN OR NOT TANDEM_WITH_FASTDDS OR NOT TANDEM_WITH_CYCLONEDDS)
  message(WARNING "the ROS 2 peers need fastddsgen, Fast DDS and Cyclone DDS: only ros2.msg2idl is registered")
  return()
endif()
set(r2_gen ${CMAKE_CURRENT_BINARY_DIR}/peer)
set(r2_types VehicleState PayloadState ObstacleTrackSet ObstacleTrack FrameHeader Vec3)
set(r2_fdds_sources "")
foreach(t IN LISTS r2_types)
  list(APPEND r2_fdds_sources ${r2_gen}/fastddsgen/${t}.cxx ${r2_gen}/fastddsgen/${t}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${r2_fdds_sources} ${r2_gen}/tandem_msgs_ros2.idl
  COMMAND ${r2_dir}/make_peer_sources.sh ${TANDEM_ROS2_PYTHON} ${TANDEM_MSG2IDL} ${TANDEM_ROS2_PACKAGE_DIR} ${r2_gen}
  DEPENDS ${TANDEM_ROS2_PACKAGE_DIR}/package.xml ${r2_dir}/make_peer_sources.sh ${r2_dir}/ros_idl_to_dds.py tandem_ros2_gen
  COMMENT "ROS 2 peers: msg2idl on tandem_msgs, fastddsgen -typeros2, rmw's DDS names for idlc"
  VERBATIM)
# Both peers' targets consume this rule's outputs; with no target of its own ahead of them, make
# runs the rule once per target, in parallel, into the same directory (a CI build failed so).
add_custom_target(ros2_peer_sources DEPENDS ${r2_fdds_sources} ${r2_gen}/tandem_msgs_ros2.idl)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
add_executable(ros2_fastdds_peer ros2_fastdds_peer.cpp ${r2_fdds_sources})
target_include_directories(ros2_fastdds_peer PRIVATE ${r2_gen}/fastddsgen ${PROJECT_SOURCE_DIR}/tests/external)  # fastdds_loopback_qos.hpp
target_link_libraries(ros2_fastdds_peer PRIVATE fastrtps fastcdr)
add_dependencies(ros2_fastdds_peer ros2_peer_sources)

find_package(CycloneDDS 0.10 REQUIRED)
idlc_generate(TARGET ros2_cyclone_peer_idl FILES ${r2_gen}/tandem_msgs_ros2.idl WARNINGS no-implicit-extensibility)
add_dependencies(ros2_cyclone_peer_idl_generate ros2_peer_sources)
add_executable(ros2_cyclone_peer ros2_cyclone_peer.c)
target_link_libraries(ros2_cyclone_peer PRIVATE ros2_cyclone_peer_idl CycloneDDS::ddsc)

set(r2_env "${r2_env};FASTDDS_PEER=$<TARGET_FILE:ros2_fastdds_peer>;CYCLONE_PEER=$<TARGET_FILE:ros2_cyclone_peer>;NODE=${TANDEM_NODE}")
# A lock-step run with the bridge (deploy/single-process-ros2.json) on each vendor, seen by both
# peers and by `tandem record --ros2`: values equal timeseries.csv, the bridge's bytes equal
# @foxglove/rosmsg2-serialization's, the recording decodes with its ros2msg schemas.
foreach(v fastdds cyclonedds)
  add_test(NAME ros2.bridge_${v} COMMAND ${r2_dir}/bridge_echo.sh ${v})
  set_tests_properties(ros2.bridge_${v} PROPERTIES ENVIRONMENT "${r2_env}" TIMEOUT 180 LABELS "ros2;integration"
                                                   RUN_SERIAL TRUE)
endforeach()
# Bad bridge settings and the local transport: errors naming the JSON path or the reason.
add_test(NAME ros2.bridge_settings_errors COMMAND ${r2_dir}/settings_errors.sh)
set_tests_properties(ros2.bridge_settings_errors PROPERTIES ENVIRONMENT "${r2_env}" TIMEOUT 120 LABELS "ros2")
# An ObstacleTrackSet from the Fast DDS peer on rt/tandem/external/obstacle_tracks, into an async
# run on each vendor (one cross-vendor): the run detects it and the formation avoids it.
foreach(v fastdds cyclonedds)
  add_test(NAME ros2.obstacle_in_${v} COMMAND ${r2_dir}/obstacle_in.sh ${v})
  set_tests_properties(ros2.obstacle_in_${v} PROPERTIES ENVIRONMENT "${r2_env}" TIMEOUT 180 LABELS "ros2;integration"
                                                        RUN_SERIAL TRUE)
endforeach()
