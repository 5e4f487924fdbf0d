# Cross-vendor wire matrix (label "interop"): one ctest entry per expanded row of
# wire_matrix.json, each running two tandem_wire_probe processes; plus checks of the matrix data.
# Rows whose vendors are not built report SKIPPED (not passed).
add_executable(interop_wire_matrix_test wire_matrix_test.cpp)
target_include_directories(interop_wire_matrix_test PRIVATE ${PROJECT_SOURCE_DIR}/components/runtime/transport/src)
target_link_libraries(interop_wire_matrix_test PRIVATE tandem_transport tandem_msgs tandem_test_support
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(interop_wire_matrix_test PRIVATE
  TANDEM_WIRE_MATRIX="${CMAKE_CURRENT_SOURCE_DIR}/wire_matrix.json"
  TANDEM_WIRE_PROBE="$<TARGET_FILE:tandem_wire_probe>")
add_dependencies(interop_wire_matrix_test tandem_wire_probe)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wire_matrix.json)
gtest_discover_tests(interop_wire_matrix_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS interop SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  ENVIRONMENT "TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
