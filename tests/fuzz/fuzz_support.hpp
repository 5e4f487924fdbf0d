// What every fuzz target of tests/fuzz shares: a scratch directory that mirrors the source tree
// (so that the relative paths in the project's files resolve), writing the input as a file, and
// the oracle for rejected input.
//
// The oracle: a loader may reject an input only with the error type its header documents and a
// message that names the file at fault (the house rule for bad input). Any other exception
// (nlohmann::json's own, std::out_of_range, std::bad_alloc, ...) escapes as an unclear error and
// is a finding: fuzz_fail() aborts, so libFuzzer records the input.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

namespace tandem::fuzz {

[[noreturn]] inline void fuzz_fail(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// The source tree the targets were built from (tests/fuzz/CMakeLists.txt).
inline std::filesystem::path source_dir() { return TANDEM_FUZZ_SOURCE_DIR; }

/// A per-process scratch directory `<tmp>/tandem-fuzz-<target>-<pid>` holding links to the source
/// tree's top-level entries, except `own_dir`, which is a real directory whose entries link to
/// the source's (so `<scratch>/scenarios/fuzz.json` sees `../components/...` and `figure-eight.json`).
/// Removed at exit.
class Scratch {
 public:
  Scratch(const std::string& target, const std::string& own_dir) {
    namespace fs = std::filesystem;
    const char* tmp = std::getenv("TMPDIR");
    root_ = fs::path(tmp && *tmp ? tmp : "/tmp") / ("tandem-fuzz-" + target + "-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    for (const auto& e : fs::directory_iterator(source_dir())) {
      const std::string name = e.path().filename().string();
      if (name == own_dir || name == ".git" || name.rfind("build", 0) == 0) continue;
      fs::create_directory_symlink(e.path(), root_ / name);
    }
    if (!own_dir.empty()) {
      fs::create_directories(root_ / own_dir);
      if (fs::is_directory(source_dir() / own_dir))
        for (const auto& e : fs::directory_iterator(source_dir() / own_dir))
          fs::create_symlink(e.path(), root_ / own_dir / e.path().filename());
    }
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

/// Writes `data` to `path` (replacing it).
inline void write_file(const std::filesystem::path& path, const uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) fuzz_fail("cannot write " + path.string());
}

/// A rejection is acceptable when its message names `file`.
inline void expect_names(const std::exception& e, const std::string& file) {
  if (std::string_view(e.what()).find(file) == std::string_view::npos)
    fuzz_fail(std::string("error does not name ") + file + ": " + e.what());
}

}  // namespace tandem::fuzz
