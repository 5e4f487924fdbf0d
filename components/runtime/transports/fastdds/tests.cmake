# Tests of the Fast DDS backend, included from CMakeLists.txt of this directory when tests are
# built. They are registered here (not in tests/transport/CMakeLists.txt, which belongs to the
# shared conformance suite) and drive the backend directly through make_fastdds_participant.
#
# This directory is configured before the top level calls find_package(GTest) and
# enable_testing(). GTest is found here for this directory's scope. Testing is not enabled in
# the parents (components/, components/runtime/), so ctest never reaches this directory's
# CTestTestfile: the test include files are handed to the top-level directory instead (end of
# this file), so every test is registered exactly once (the Cyclone backend does the same).
find_package(GTest REQUIRED)
include(GoogleTest)

set(fdds_test_src ${fdds_repo_root}/tests/transport)

# Internal access for the tests: converters, registry, vendor QoS (never for components).
add_library(tandem_transport_fastdds_internal INTERFACE)
target_include_directories(tandem_transport_fastdds_internal INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/src ${fdds_glue_dir} ${fdds_fastddsgen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/../../transport/src)
target_compile_definitions(tandem_transport_fastdds_internal INTERFACE TANDEM_HAVE_FASTDDS)
target_link_libraries(tandem_transport_fastdds_internal INTERFACE tandem_transport_fastdds fastrtps fastcdr)

# A helper process for the multi-process and network-namespace tests (not a test itself).
add_executable(tandem_fastdds_probe ${fdds_test_src}/fastdds_probe.cpp)
target_link_libraries(tandem_fastdds_probe PRIVATE tandem_transport_fastdds_internal tandem_test_support)

tandem_add_gtest(fastdds_convert_test
  SOURCES ${fdds_test_src}/fastdds_convert_test.cpp
  LIBS tandem_transport_fastdds_internal
  LABELS transport TIMEOUT 120)

tandem_add_gtest(fastdds_pubsub_test
  SOURCES ${fdds_test_src}/fastdds_pubsub_test.cpp
  LIBS tandem_transport_fastdds_internal nlohmann_json::nlohmann_json
  LABELS transport TIMEOUT 120)
target_compile_definitions(fastdds_pubsub_test PRIVATE TANDEM_TOPICS_JSON="${TANDEM_TOPICS_JSON}")

tandem_add_gtest(fastdds_qos_test
  SOURCES ${fdds_test_src}/fastdds_qos_test.cpp
  LIBS tandem_transport_fastdds_internal
  LABELS transport TIMEOUT 120)

tandem_add_gtest(fastdds_gettid_cache_test
  SOURCES ${fdds_test_src}/fastdds_gettid_cache_test.cpp
  LIBS tandem_transport_fastdds_internal
  LABELS transport TIMEOUT 60)

tandem_add_gtest(fastdds_pinning_test
  SOURCES ${fdds_test_src}/fastdds_pinning_test.cpp
  LIBS tandem_transport_fastdds_internal
  LABELS transport TIMEOUT 180)
target_compile_definitions(fastdds_pinning_test PRIVATE TANDEM_FASTDDS_PROBE="$<TARGET_FILE:tandem_fastdds_probe>")
add_dependencies(fastdds_pinning_test tandem_fastdds_probe)

# Discovery against a pinned Cyclone DDS participant in the same executable (both vendors in one
# binary, dds-runtime.md A.3). Built whenever Cyclone DDS 0.10 is installed, because the test
# needs only its C library, not the Cyclone backend.
find_package(CycloneDDS 0.10 QUIET)
if(CycloneDDS_FOUND)
  tandem_add_gtest(fastdds_cyclone_discovery_test
    SOURCES ${fdds_test_src}/fastdds_cyclone_discovery_test.cpp
    LIBS tandem_transport_fastdds_internal CycloneDDS::ddsc
    LABELS transport TIMEOUT 120)
endif()

# The knobs file is validated strictly at build time; this checks that bad files really fail.
# A plain test, written as a ctest include script so that it is registered at the top level too.
set(fdds_knobs_test_include ${CMAKE_CURRENT_BINARY_DIR}/fastdds_knobs_test_include.cmake)
file(WRITE ${fdds_knobs_test_include}
  "add_test(fastdds_knobs_rejects_bad_files \"${Python3_EXECUTABLE}\" \"${fdds_test_src}/fastdds_knobs_test.py\" "
  "\"${fdds_codegen}\" \"${fdds_knobs}\")\n"
  "set_tests_properties(fastdds_knobs_rejects_bad_files PROPERTIES LABELS transport TIMEOUT 60)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${fdds_knobs_test_include})

get_property(fdds_test_includes DIRECTORY PROPERTY TEST_INCLUDE_FILES)
set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES "")
set_property(DIRECTORY ${CMAKE_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${fdds_test_includes})
