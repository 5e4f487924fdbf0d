# Recorder tests: the MCAP core (label "core").
tandem_add_gtest(test_recorder_core
  SOURCES test_mcap_core.cpp
  LIBS tandem_recorder_core
  LABELS core
  TIMEOUT 300)
# The full-disk case on a small tmpfs (skipped where none can be mounted).
add_test(NAME recorder.full_disk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.sh $<TARGET_FILE:test_recorder_core>)
set_tests_properties(recorder.full_disk PROPERTIES LABELS "recorder;core" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# Real recordings checked by the official npm readers (tests/mcap, installed with npm ci):
# Cyclone one process per component, Fast DDS in one process, and a mixed-vendor run; and the
# file of a recorder killed with -9, recovered. Labels: recorder, integration.
find_program(TANDEM_NODE node)
set(rec_env "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
function(tandem_add_recorder_test name)
  cmake_parse_arguments(R "" "TIMEOUT" "COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${R_COMMAND})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${rec_env}" TIMEOUT ${R_TIMEOUT} LABELS "recorder;integration"
                                          RUN_SERIAL TRUE)
endfunction()
if(TANDEM_NODE)
  set(d ${CMAKE_CURRENT_SOURCE_DIR})
  if(TANDEM_WITH_CYCLONEDDS)
    tandem_add_recorder_test(recorder.validate_cyclonedds_per_component TIMEOUT 300
                             COMMAND ${d}/record_validate.sh launch per-component.json cyclonedds 3)
    tandem_add_recorder_test(recorder.kill_recover_cyclonedds TIMEOUT 300 COMMAND ${d}/record_kill_recover.sh cyclonedds)
    tandem_add_recorder_test(recorder.standalone_async_sigterm_cyclonedds TIMEOUT 300 COMMAND ${d}/record_signal.sh cyclonedds TERM)
    tandem_add_recorder_test(recorder.async_per_component_cyclonedds TIMEOUT 300 COMMAND ${d}/record_async.sh cyclonedds)
  endif()
  if(TANDEM_WITH_FASTDDS)
    tandem_add_recorder_test(recorder.validate_fastdds_single_process TIMEOUT 300
                             COMMAND ${d}/record_validate.sh run single-process.json fastdds 3)
    tandem_add_recorder_test(recorder.standalone_async_sigint_fastdds TIMEOUT 300 COMMAND ${d}/record_signal.sh fastdds INT)
    tandem_add_recorder_test(recorder.async_per_component_fastdds TIMEOUT 300 COMMAND ${d}/record_async.sh fastdds)
  endif()
  if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
    tandem_add_recorder_test(recorder.validate_mixed_vendor TIMEOUT 300
                             COMMAND ${d}/record_validate.sh launch mixed-vendor.json cyclonedds 3)
  endif()
  tandem_add_recorder_test(recorder.validate_local TIMEOUT 300 COMMAND ${d}/record_validate.sh run single-process.json local 3)
else()
  message(WARNING "node not found: the MCAP validation tests (tests/recorder) are not registered")
endif()

# Golden files: every topic type's generated schema text parsed by the npm parser, and values
# encoded by the neutral XCDR1 encoder decoded equal by the npm decoder (each compression).
add_executable(mcap_golden_writer golden_writer.cpp)
target_link_libraries(mcap_golden_writer PRIVATE tandem_recorder_core tandem_transport_api nlohmann_json::nlohmann_json)
set_property(GLOBAL APPEND PROPERTY TANDEM_TIER_BINARIES mcap_golden_writer)  # recorder.golden_write: core
if(TANDEM_NODE)
  add_test(NAME recorder.golden_write COMMAND mcap_golden_writer ${CMAKE_CURRENT_BINARY_DIR}/golden)
  set_tests_properties(recorder.golden_write PROPERTIES FIXTURES_SETUP mcap_golden LABELS "recorder;core")
  foreach(c none lz4 zstd)
    add_test(NAME recorder.golden_decode_${c} COMMAND ${TANDEM_NODE} ${PROJECT_SOURCE_DIR}/tests/mcap/golden.mjs
             ${CMAKE_CURRENT_BINARY_DIR}/golden/golden-${c}.mcap)
    add_test(NAME recorder.golden_validate_${c} COMMAND ${TANDEM_NODE} ${PROJECT_SOURCE_DIR}/tests/mcap/validate.mjs
             ${CMAKE_CURRENT_BINARY_DIR}/golden/golden-${c}.mcap --no-dds)
    set_tests_properties(recorder.golden_decode_${c} recorder.golden_validate_${c} PROPERTIES FIXTURES_REQUIRED mcap_golden LABELS "recorder;core")
  endforeach()
endif()

# Replay: a recorded run's inputs into a fresh controller / cable reproduce its digests and
# outputs bit for bit; across vendors (recorded on one, replayed on the other).
if(TANDEM_NODE AND TANDEM_WITH_CYCLONEDDS)
  tandem_add_recorder_test(recorder.replay_controller_cyclonedds TIMEOUT 300
                           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_reproduce.sh controller cyclonedds cyclonedds)
  tandem_add_recorder_test(recorder.replay_cable_cyclonedds TIMEOUT 300
                           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_reproduce.sh cable cyclonedds cyclonedds)
  if(TANDEM_WITH_FASTDDS)
    tandem_add_recorder_test(recorder.replay_controller_cyclone_to_fastdds TIMEOUT 300
                             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_reproduce.sh controller cyclonedds fastdds cyclonedds)
  endif()
  # The same with undecodable payloads inserted into the recording, replayed on each vendor:
  # each is left out and counted, and the controller's digests and outputs do not change.
  add_executable(corrupt_payloads corrupt_payloads.cpp)
  target_link_libraries(corrupt_payloads PRIVATE tandem_recorder_core)
  tandem_add_recorder_test(recorder.replay_corrupted_cyclonedds TIMEOUT 300
                           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_reproduce.sh controller cyclonedds cyclonedds)
  set_property(TEST recorder.replay_corrupted_cyclonedds APPEND PROPERTY ENVIRONMENT "CORRUPT_TOOL=$<TARGET_FILE:corrupt_payloads>")
  if(TANDEM_WITH_FASTDDS)
    tandem_add_recorder_test(recorder.replay_corrupted_fastdds TIMEOUT 300
                             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_reproduce.sh controller cyclonedds fastdds cyclonedds)
    set_property(TEST recorder.replay_corrupted_fastdds APPEND PROPERTY ENVIRONMENT "CORRUPT_TOOL=$<TARGET_FILE:corrupt_payloads>")
  endif()
endif()
