# The live view: its core (label "core"), and `tandem view` checked by Foxglove's own client
# (tests/view/client.mjs, npm packages pinned by package-lock.json) on real runs (label "view").
tandem_add_gtest(test_view_core
  SOURCES test_view_core.cpp
  LIBS tandem_view_core
  LABELS "core;view"
  TIMEOUT 120)

find_program(TANDEM_NODE node)
set(view_env "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
function(tandem_add_view_test name)
  cmake_parse_arguments(V "" "TIMEOUT" "LABELS;COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${V_COMMAND})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${view_env}" TIMEOUT ${V_TIMEOUT} LABELS "${V_LABELS}"
                                          RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endfunction()
if(TANDEM_NODE)
  set(d ${CMAKE_CURRENT_SOURCE_DIR})
  if(TANDEM_WITH_CYCLONEDDS)
    # live: per component, Cyclone; then the recording of the same run served from its file
    tandem_add_view_test(view.live_cyclonedds_per_component TIMEOUT 600 LABELS "view;integration"
                         COMMAND ${d}/view_live.sh launch per-component.json cyclonedds 3)
    tandem_add_view_test(view.live_cyclonedds_per_component_20s TIMEOUT 1800 LABELS "view;integration;soak"
                         COMMAND ${d}/view_live.sh launch per-component.json cyclonedds 20)
    tandem_add_view_test(view.live_page_chromium TIMEOUT 900 LABELS "view;integration"
                         COMMAND ${d}/view_page.sh cyclonedds)
    tandem_add_view_test(view.secure_cyclonedds TIMEOUT 600 LABELS "view;integration;security"
                         COMMAND ${d}/view_secure.sh cyclonedds)
    tandem_add_view_test(view.slow_and_late_clients TIMEOUT 900 LABELS "view;integration"
                         COMMAND ${d}/view_slow_client.sh cyclonedds)
    # a Foxglove client publishes an obstacle track into an async run (--allow-publish)
    tandem_add_view_test(view.publish_obstacle_track TIMEOUT 300 LABELS "view;integration"
                         COMMAND ${d}/view_publish.sh cyclonedds)
  endif()
  if(TANDEM_WITH_FASTDDS)
    # 10 s: a Fast DDS run that starts after the view can take up to the participant announcement
    # period to meet it (docs/known-limitations.md), and a one-process run steps at 20-40x real time
    tandem_add_view_test(view.live_fastdds_single_process TIMEOUT 600 LABELS "view;integration"
                         COMMAND ${d}/view_live.sh run single-process.json fastdds 10)
  endif()
endif()
