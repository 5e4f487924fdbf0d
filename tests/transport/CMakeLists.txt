# Transport tests (label "transport"): the conformance suite and QoS read-back run against every
# vendor linked into tandem_transport; the loader, topic-table, factory and local-backend tests
# need no DDS. The vendor backends register their own white-box tests from their directories.
set(tandem_transport_test_libs tandem_transport tandem_msgs)

tandem_add_gtest(transport_conformance_test
  SOURCES conformance_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 120)

tandem_add_gtest(transport_qos_readback_test
  SOURCES qos_readback_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)

tandem_add_gtest(transport_selfcheck_test
  SOURCES selfcheck_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 180)

tandem_add_gtest(transport_qos_loader_test
  SOURCES qos_loader_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)

tandem_add_gtest(transport_topics_test
  SOURCES topics_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)

tandem_add_gtest(transport_factory_test
  SOURCES transport_factory_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)
# The build says which backends exist; the test checks that they are really linked.
if(TARGET tandem_transport_fastdds)
  target_compile_definitions(transport_factory_test PRIVATE TANDEM_TEST_EXPECT_FASTDDS)
endif()
if(TARGET tandem_transport_cyclonedds)
  target_compile_definitions(transport_factory_test PRIVATE TANDEM_TEST_EXPECT_CYCLONEDDS)
endif()

tandem_add_gtest(transport_local_backend_test
  SOURCES local_backend_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)

# The bus self-check tool itself, as a user runs it (every vendor, lock-step profiles). It takes
# its domain from the same lock files as the gtests (tests/support/test_domain.hpp).
add_executable(transport_bus_check_runner bus_check_runner.cpp)
target_link_libraries(transport_bus_check_runner PRIVATE tandem_test_support)
target_compile_definitions(transport_bus_check_runner PRIVATE TANDEM_BUS_CHECK="$<TARGET_FILE:tandem_bus_check>")
add_dependencies(transport_bus_check_runner tandem_bus_check)
add_test(NAME transport_bus_check_tool COMMAND transport_bus_check_runner)
set_tests_properties(transport_bus_check_tool PROPERTIES LABELS transport TIMEOUT 180)

tandem_add_gtest(transport_qos_rules_test
  SOURCES qos_rules_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 60)

# The raw-sample path (take_raw) and the neutral XCDR1 codec, on every vendor and across pairs.
tandem_add_gtest(transport_raw_sample_test
  SOURCES raw_sample_test.cpp
  LIBS ${tandem_transport_test_libs}
  LABELS transport TIMEOUT 180)
