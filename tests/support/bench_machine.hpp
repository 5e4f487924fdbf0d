// The machine a benchmark ran on, for its printed context (benchmarks state where they ran).
#pragma once
#include <benchmark/benchmark.h>
#include <sched.h>

#include <fstream>
#include <string>

namespace tandem::test {

/// The "model name" line of /proc/cpuinfo.
inline std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "unknown";
}

/// What `nproc` prints: the CPUs this process may run on.
inline int online_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : -1;
}

/// Adds cpu_model and nproc to Google Benchmark's context (call before the benchmarks run).
inline void add_machine_context() {
  benchmark::AddCustomContext("cpu_model", cpu_model_name());
  benchmark::AddCustomContext("nproc", std::to_string(online_cpus()));
}

}  // namespace tandem::test
