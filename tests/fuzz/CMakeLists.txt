# The libFuzzer targets (fuzz_<what>.cpp), one per parser or decoder, each calling the entry point
# the CLI uses. Configured only in a fuzz build (TANDEM_FUZZ=ON, clang; tests/fuzz/run.sh makes
# one in its own directory); the default build registers the `fuzz` ctest label, which runs
# run.sh for a bounded time (docs/robustness.md).
if(TANDEM_FUZZ)
  find_package(OpenSSL REQUIRED)
  set(fuzz_libs_scenario tandem_scenario)
  set(fuzz_libs_campaign tandem_scenario)
  set(fuzz_libs_deployment tandem_transport tandem_executors tandem_common)
  set(fuzz_libs_qos_xml tandem_transport)
  set(fuzz_libs_topics tandem_transport)
  set(fuzz_libs_track_file tandem_obstacles_core)
  set(fuzz_libs_track_fusion tandem_controller_core)
  set(fuzz_libs_mcap tandem_recorder_core)
  set(fuzz_libs_xcdr1 tandem_transport_api)
  set(fuzz_libs_pki tandem_security OpenSSL::Crypto)
  set(TANDEM_FUZZ_TARGETS scenario deployment campaign qos_xml topics track_file track_fusion mcap xcdr1 pki)
  add_custom_target(fuzz_all)
  foreach(t IN LISTS TANDEM_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_libs_${t}})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${t} PRIVATE TANDEM_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(fuzz_all fuzz_${t})
  endforeach()
  # The deployment loader lives in the app; only its one source is needed.
  target_sources(fuzz_deployment PRIVATE ${PROJECT_SOURCE_DIR}/components/app/src/deployment.cpp)
  target_include_directories(fuzz_deployment PRIVATE ${PROJECT_SOURCE_DIR}/components/app/src)
  add_executable(fuzz_seeds fuzz_seeds.cpp)
  target_link_libraries(fuzz_seeds PRIVATE tandem_recorder_core tandem_obstacles_core tandem_security tandem_transport_api)
  add_dependencies(fuzz_all fuzz_seeds)
  return()
endif()

# Default build: the `fuzz` label. One test builds the fuzz build (its own directory under this
# build tree, ccache if present), replays every regression input and runs each target for
# TANDEM_FUZZ_SECONDS; any finding fails it.
# 5 s: the fuzz build from scratch takes about 9 CPU-minutes (clang, ASan, UBSan; measured with
# `time tests/fuzz/run.sh`), so on 2 idle cores the test adds about 4.5 min of build and 25 s of
# fuzzing (two targets at a time) to the default set.
set(TANDEM_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz target runs in the fuzz ctest")
find_program(TANDEM_CLANGXX clang++-14)
if(TANDEM_CLANGXX)
  add_test(NAME fuzz.all
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --seconds ${TANDEM_FUZZ_SECONDS}
                   --build-dir ${PROJECT_BINARY_DIR}/fuzz-build --jobs 2)
  # The timeout allows for a loaded machine: the cold build took 55 min of wall time at load 20-48.
  set_tests_properties(fuzz.all PROPERTIES LABELS fuzz TIMEOUT 3600 RUN_SERIAL TRUE)
  # The core and component tiers under ASan + UBSan (label sanitize), built in the same fuzz
  # build after fuzz.all, so that only the tests' sources and the libraries no fuzz target needs
  # are compiled; any failure or sanitizer report fails it (tests/stress/sanitize.sh).
  add_test(NAME sanitize.core_components
           COMMAND ${PROJECT_SOURCE_DIR}/tests/stress/sanitize.sh address
                   --fuzz-build ${PROJECT_BINARY_DIR}/fuzz-build --jobs 2)
  # Serial: it builds and runs its own tests two at a time; the timeout allows for a loaded machine.
  set_tests_properties(sanitize.core_components PROPERTIES LABELS sanitize TIMEOUT 3600 RUN_SERIAL TRUE
                       DEPENDS fuzz.all)
else()
  message(STATUS "clang++-14 not found: the fuzz test is not registered (deploy/install-deps.sh installs it)")
endif()
