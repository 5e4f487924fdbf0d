# Cable core tests (label "core"): analytic and reference checks of tandem_cable_core.
tandem_add_gtest(test_cable_core
  SOURCES
    test_cable_params.cpp
    test_cable_static.cpp
    test_cable_swing.cpp
    test_cable_stability.cpp
    test_cable_ground.cpp
    test_cable_drag.cpp
    test_cable_coupling.cpp
    test_cable_determinism.cpp
    test_cable_kernels.cpp
  LIBS tandem_cable_core
  LABELS core
  TIMEOUT 120)
# test_cable_kernels.cpp checks the core's private per-element loops (src/cable_kernels.hpp).
target_include_directories(test_cable_core PRIVATE ${PROJECT_SOURCE_DIR}/components/cable/core/src)

tandem_add_benchmark(bench_cable_step
  SOURCES bench_cable_step.cpp
  LIBS tandem_cable_core)
if(TARGET bench_cable_step)
  target_compile_definitions(bench_cable_step PRIVATE TANDEM_CABLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
