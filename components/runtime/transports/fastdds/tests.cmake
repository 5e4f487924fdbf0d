# Tests of the Fast DDS backend, included from CMakeLists.txt of this directory when tests are
# built. They are registered here (not in tests/transport/CMakeLists.txt, which belongs to the
# shared conformance suite) and drive the backend directly through make_fastdds_participant.
#
# This directory is configured before the top level calls find_package(GTest) and
# enable_testing(), so both are done here for this directory's scope.
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()

set(fdds_test_src ${fdds_repo_root}/tests/transport)

# Internal access for the tests: converters, registry, vendor QoS (never for components).
add_library(tandem_transport_fastdds_internal INTERFACE)
target_include_directories(tandem_transport_fastdds_internal INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/src ${fdds_glue_dir} ${fdds_fastddsgen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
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
add_test(NAME fastdds_knobs_rejects_bad_files
  COMMAND Python3::Interpreter ${fdds_test_src}/fastdds_knobs_test.py ${fdds_codegen} ${fdds_knobs})
set_tests_properties(fastdds_knobs_rejects_bad_files PROPERTIES LABELS transport TIMEOUT 60)
