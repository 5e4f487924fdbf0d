# The speed benchmark's helpers (tests/bench/bench_speed.py runs them; ctest does not).
if(NOT TANDEM_BUILD_BENCHMARKS)
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)
# The compute floor: the cores of a run called directly, no executor, no transport.
add_executable(bench_floor bench_floor.cpp)
target_link_libraries(bench_floor PRIVATE tandem_scenario tandem_controller_core tandem_helicopter_core tandem_cable_core)
# One-way latency of a lock-step frame through the transport, per vendor.
add_executable(bench_pingpong bench_pingpong.cpp)
target_link_libraries(bench_pingpong PRIVATE tandem_transport CLI11::CLI11)
# The recorder core's own throughput (MCAP writer: messages/s, MB/s, inline and queued).
add_executable(bench_recorder_core bench_recorder_core.cpp)
target_link_libraries(bench_recorder_core PRIVATE tandem_recorder_core CLI11::CLI11)
# Benchmarks of real deployments (not run by ctest either): the control path's latency on loopback.
if(TANDEM_WITH_CYCLONEDDS OR TANDEM_WITH_FASTDDS)
  find_package(benchmark REQUIRED)
  add_executable(bench_state_to_command bench_state_to_command.cpp)
  target_link_libraries(bench_state_to_command PRIVATE tandem_transport tandem_controller_core tandem_test_support
                                                       benchmark::benchmark)
endif()
# What one meeting of two threads costs (the case against stepping one process on two threads).
add_executable(bench_thread_handoff bench_thread_handoff.cpp)
target_link_libraries(bench_thread_handoff PRIVATE Threads::Threads)
