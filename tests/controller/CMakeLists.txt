# Formation controller core tests (label "core"). The closed-loop tests run the controller
# against the kinematic vehicle core.
tandem_add_gtest(test_controller_core
  SOURCES
    test_params.cpp
    test_jacobians.cpp
    test_nullspace.cpp
    test_reference.cpp
    test_degenerate.cpp
    test_errata.cpp
    test_determinism.cpp
    test_allocation.cpp
    test_track_fusion.cpp
  LIBS tandem_controller_core tandem_kinematic_core
  LABELS core
  TIMEOUT 120)

# Fallback for running the binary outside ctest (which sets TANDEM_SOURCE_DIR).
target_compile_definitions(test_controller_core PRIVATE TANDEM_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")

tandem_add_gtest(test_controller_closed_loop
  SOURCES test_closed_loop.cpp test_strong_wind.cpp
  LIBS tandem_controller_core tandem_kinematic_core
  LABELS core
  TIMEOUT 120)

tandem_add_benchmark(bench_controller_tick
  SOURCES bench_controller_tick.cpp
  LIBS tandem_controller_core)
