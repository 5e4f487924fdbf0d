cmake_minimum_required(VERSION 3.22)
project(tandem VERSION 0.1.0 LANGUAGES C CXX)

# idlc_generate's INTERFACE_SOURCES must stay GENERATED across directories (dds-runtime.md A.6).
if(POLICY CMP0118)
  cmake_policy(SET CMP0118 NEW)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TANDEM_WITH_FASTDDS "Build the Fast DDS 2.9 transport backend" ON)
option(TANDEM_WITH_CYCLONEDDS "Build the Cyclone DDS 0.10 transport backend" ON)
option(TANDEM_BUILD_TESTS "Build the test suite" ON)
option(TANDEM_BUILD_BENCHMARKS "Build the Google Benchmarks" ON)
# For working on one area in isolation: a list of top-level area names (e.g. "cable;controller")
# whose component and test directories are configured; empty = everything.
set(TANDEM_ONLY "" CACHE STRING "Configure only these areas (empty = all)")

# Determinism: no FMA contraction and no fast-math, so that every process of a run and every
# placement computes the same bits (dds-runtime.md B.1.2).
# Designated initialisers that leave fields at their defaults are intended (InputOptions).
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off -fno-fast-math)

# Robustness builds (docs/robustness.md), each in a build directory of its own, never the
# Release one. TANDEM_SANITIZE: sanitizers over everything built ("address,undefined" or
# "thread"); a report stops the process (no recovery), so a test that triggers one fails.
# TANDEM_FUZZ (clang only): every library instrumented for libFuzzer with ASan and UBSan, and
# only the fuzz targets of tests/fuzz configured (tests/fuzz/run.sh drives it).
set(TANDEM_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread (empty = none)")
option(TANDEM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; its own build directory)" OFF)
if(TANDEM_SANITIZE)
  add_compile_options(-fsanitize=${TANDEM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TANDEM_SANITIZE})
endif()
if(TANDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TANDEM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Under the sanitizers Eigen's small functions (EIGEN_STRONG_INLINE: plain `inline` on gcc and
# clang) grow past the inliner's threshold with their checks and stay calls: the cable
# simulations ran 5 times slower than with them forced inline (the checks stay in the inlined
# code; docs/robustness.md). Clang's ASan + UBSan builds (the fuzz build, which CI runs the
# simulation tiers in); gcc rejects always_inline where it cannot inline, so its builds keep
# Eigen as it is.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND (TANDEM_FUZZ OR TANDEM_SANITIZE MATCHES "address"))
  add_compile_definitions("EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

include(cmake/TandemHelpers.cmake)

# Testing is enabled before the components, so backends may register tests of their own.
if(TANDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(idl)
add_subdirectory(components)
# The install rules need the tandem executable (not configured when TANDEM_ONLY leaves out app).
if(TARGET tandem)
  include(cmake/TandemInstall.cmake)
endif()

# A fuzz build with tests on also builds the test suite with its sanitizers (tests/fuzz is one
# of the test directories; in a fuzz build it configures the fuzz targets).
if(TANDEM_BUILD_TESTS)
  add_subdirectory(tests)
elseif(TANDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
