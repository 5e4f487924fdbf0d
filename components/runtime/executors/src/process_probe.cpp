#include "tandem/runtime/process_probe.hpp"

#include <sys/stat.h>

#include <fstream>
#include <string>

#include "tandem/common/digest.hpp"

namespace tandem::runtime {

uint64_t this_host_tag() {
  std::ifstream boot("/proc/sys/kernel/random/boot_id");
  std::string boot_id;
  struct stat ns {};
  if (!(boot >> boot_id) || boot_id.empty() || stat("/proc/self/ns/pid", &ns) != 0) return 0;
  const uint64_t h = common::text_hash64(boot_id + "/" + std::to_string(ns.st_dev) + ":" + std::to_string(ns.st_ino));
  return h == 0 ? 1 : h;
}

ProcessState probe_process(int32_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return ProcessState::Gone;
  // "pid (comm) S ...": comm may hold spaces and parentheses, the state follows the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos || close + 2 >= line.size()) return ProcessState::Gone;
  switch (line[close + 2]) {
    case 'Z':
    case 'X':
    case 'x':
      return ProcessState::Gone;
    case 'T':
    case 't':
      return ProcessState::Stopped;
    default:
      return ProcessState::Running;
  }
}

const char* to_string(ProcessState s) {
  switch (s) {
    case ProcessState::Running: return "running";
    case ProcessState::Stopped: return "stopped";
    case ProcessState::Gone: return "gone";
  }
  return "?";
}

}  // namespace tandem::runtime
