# Small helpers shared by every directory.

# tandem_add_core(NAME SOURCES...): a middleware-free core library. It links Eigen and
# nlohmann-json only, so no DDS header can creep in.
function(tandem_add_core name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
endfunction()

# tandem_add_gtest(NAME SOURCES... LIBS ...): one gtest binary, every TEST a ctest entry.
# Tests that open DDS participants take their domain from tests/support/test_domain.hpp,
# which hands every concurrently running process its own domain id.
function(tandem_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} tandem_test_support GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # Sanitizer builds run the same tests many times slower (tests/stress/sanitize.sh sets it).
  if(TANDEM_TEST_TIMEOUT_FACTOR)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${TANDEM_TEST_TIMEOUT_FACTOR}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}"
    ENVIRONMENT "TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
  # The binaries of the core and component tiers: the target tests_core_components builds them
  # (tests/CMakeLists.txt), for runs of those tiers alone (tests/stress/sanitize.sh).
  if("core" IN_LIST T_LABELS OR "components" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY TANDEM_TIER_BINARIES ${name})
  endif()
endfunction()

# tandem_add_benchmark(NAME SOURCES... LIBS ...): a Google Benchmark binary (not run by ctest).
function(tandem_add_benchmark name)
  if(NOT TANDEM_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} tandem_test_support benchmark::benchmark benchmark::benchmark_main)
endfunction()

# tandem_dir_selected(DIR OUT): true when TANDEM_ONLY is empty, DIR is always needed (common,
# support), or DIR's first path element is listed in TANDEM_ONLY.
function(tandem_dir_selected dir out)
  string(REGEX REPLACE "/.*" "" area "${dir}")
  if("${TANDEM_ONLY}" STREQUAL "" OR area STREQUAL "common" OR area IN_LIST TANDEM_ONLY)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# tandem_fastddsgen(IDL OUT_DIR OUTPUTS_VAR COMMENT): runs Fast DDS's fastddsgen on IDL into
# OUT_DIR and sets OUTPUTS_VAR to the four files it writes (<name>.h/.cxx and
# <name>PubSubTypes.h/.cxx). Used by the Fast DDS backend (on its wrapped copy of the IDL) and
# by the independent external client (on the IDL as it is).
function(tandem_fastddsgen idl out_dir outputs_var comment)
  find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
  get_filename_component(stem ${idl} NAME_WE)
  set(outputs ${out_dir}/${stem}.h ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    # fastddsgen fails (rc 255) when the -d directory does not exist (dds-runtime.md A.1).
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    # No -typeobject: Cyclone rejects Fast DDS endpoints that carry one (dds-runtime.md A.2.6);
    # no -typeros2: it changes the type names.
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${out_dir} ${idl}
    DEPENDS ${idl}
    COMMENT "${comment}"
    VERBATIM)
  set(${outputs_var} ${outputs} PARENT_SCOPE)
endfunction()
