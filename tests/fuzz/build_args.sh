# shellcheck shell=bash
# The fuzz build's configuration, sourced by tests/fuzz/run.sh and tests/stress/sanitize.sh
# (which builds the core and component tests in the same directory, so that a run of both
# compiles the libraries once): clang-14, every library instrumented for libFuzzer with ASan and
# UBSan (TANDEM_FUZZ), -O2 with line tables (enough for symbolised reports) and assertions kept (no NDEBUG), no DDS vendor (no
# fuzz target needs one; the tests run on the in-process transport), tests configured (built
# only when asked for), no benchmarks.
fuzz_cmake_args=(-DTANDEM_FUZZ=ON -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only"
  -DTANDEM_WITH_FASTDDS=OFF -DTANDEM_WITH_CYCLONEDDS=OFF -DTANDEM_BUILD_BENCHMARKS=OFF -DTANDEM_BUILD_TESTS=ON)
if command -v ccache >/dev/null; then
  fuzz_cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
