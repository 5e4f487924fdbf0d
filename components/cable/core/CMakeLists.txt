# Cable and payload core (cable-payload-model.md): two chains of point masses and a shared
# payload, RK4 at 1 ms, coupled to the vehicles through exchanged joint states. Pure: Eigen,
# nlohmann-json and the shared header-only laws only; no DDS, no wall clock.
tandem_add_core(tandem_cable_core
  src/cable_params.cpp
  src/cable_state.cpp
  src/cable_model.cpp
  src/cable_initial_states.cpp
)
target_link_libraries(tandem_cable_core PUBLIC tandem_common)
# The model's per-element loops (src/cable_kernels.cpp) take square roots of sums of squares
# (never negative) and choose between two computed values where the force laws branch (spring
# slack, ground contact): without errno to set and with FP exceptions as non-stop flags (the
# project never traps on them), the compiler vectorises them. Neither option changes a value:
# -fno-math-errno only drops the errno write of sqrt, -fno-trapping-math only lets a value be
# computed and then not used (-ffp-contract=off and -fno-fast-math stay in force). On x86-64
# the same file is built a second time with AVX2, chosen at run time if the CPU has it.
set(TANDEM_CABLE_KERNEL_OPTIONS -fno-math-errno -fno-trapping-math)
target_sources(tandem_cable_core PRIVATE src/cable_kernels.cpp)
set_source_files_properties(src/cable_kernels.cpp PROPERTIES COMPILE_OPTIONS "${TANDEM_CABLE_KERNEL_OPTIONS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_library(tandem_cable_kernels_avx2 OBJECT src/cable_kernels.cpp)
  set_target_properties(tandem_cable_kernels_avx2 PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(tandem_cable_kernels_avx2 PRIVATE ${TANDEM_CABLE_KERNEL_OPTIONS} -mavx2)
  target_compile_definitions(tandem_cable_kernels_avx2 PRIVATE TANDEM_CABLE_KERNELS_AVX2)
  target_sources(tandem_cable_core PRIVATE $<TARGET_OBJECTS:tandem_cable_kernels_avx2>)
  target_compile_definitions(tandem_cable_core PRIVATE TANDEM_CABLE_HAVE_AVX2)
endif()
