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
