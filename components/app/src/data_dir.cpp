#include "data_dir.hpp"

#include <unistd.h>

#include <climits>
#include <stdexcept>

#ifndef TANDEM_SOURCE_DIR
#error "TANDEM_SOURCE_DIR must name the source tree (set by components/app/CMakeLists.txt)"
#endif

namespace tandem::app {

namespace fs = std::filesystem;

namespace {

/// Every data directory holds the topic table; a directory without it is not one.
bool holds_data(const fs::path& dir) { return fs::is_regular_file(dir / "idl" / "topics.json"); }

}  // namespace

std::string self_exe_path() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return "tandem";
}

DataDir locate_data_dir(const fs::path& exe, const fs::path& source_dir) {
  const fs::path installed = (exe.parent_path() / ".." / "share" / "tandem").lexically_normal();
  if (holds_data(installed)) return {installed, installed / "report"};
  if (holds_data(source_dir)) return {source_dir, source_dir / "components" / "report"};
  throw std::runtime_error("no tandem data directory: neither " + installed.string() + " (installed) nor " +
                           source_dir.string() + " (the source tree) holds idl/topics.json; give the file's path");
}

const DataDir& data_dir() {
  static const DataDir d = locate_data_dir(self_exe_path(), TANDEM_SOURCE_DIR);
  return d;
}

std::string default_data_file(const std::string& relative) { return (data_dir().root / relative).string(); }

}  // namespace tandem::app
