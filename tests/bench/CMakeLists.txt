# Benchmarks of real deployments (not run by ctest): the control path's latency on loopback.
if(TANDEM_WITH_CYCLONEDDS OR TANDEM_WITH_FASTDDS)
  find_package(benchmark REQUIRED)
  add_executable(bench_state_to_command bench_state_to_command.cpp)
  target_link_libraries(bench_state_to_command PRIVATE tandem_transport tandem_controller_core tandem_test_support
                                                       benchmark::benchmark)
endif()
