// libFuzzer target: the MCAP reader, strict and salvaging (McapReader::open, as `tandem replay`,
// `tandem record info` and the report read recordings), and `tandem record recover`
// (recorder::recover). Oracles: a rejection is a McapError naming the file; a file the strict
// reader accepts reads the same messages when salvaged; what recover writes is a complete file
// that the strict reader accepts, holding exactly the messages recover counted.
#include <filesystem>
#include <string>

#include "fuzz_support.hpp"
#include "tandem/recorder/mcap.hpp"

using namespace tandem;
namespace fs = std::filesystem;

namespace {
/// Reads every message; the count, or -1 when the reader rejects the file (checked to name it).
long long read_messages(const std::string& path, bool salvage) {
  try {
    const recorder::McapReader r = recorder::McapReader::open(path, salvage);
    long long n = 0;
    r.for_each_message([&](const recorder::MessageView& m) {
      if (m.size > 0 && m.data == nullptr) fuzz::fuzz_fail("a message without data");
      ++n;
    });
    return n;
  } catch (const recorder::McapError& e) {
    fuzz::expect_names(e, fs::path(path).filename().string());
    return -1;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch("mcap", "");
  static const fs::path input = scratch.root() / "fuzz.mcap.active";
  static const fs::path output = scratch.root() / "fuzz-recovered.mcap";
  fuzz::write_file(input, data, size);
  const long long strict = read_messages(input.string(), false);
  const long long salvaged = read_messages(input.string(), true);
  if (strict >= 0 && salvaged != strict)
    fuzz::fuzz_fail("salvaging a complete file reads " + std::to_string(salvaged) + " messages, strict " + std::to_string(strict));
  std::error_code ec;
  fs::remove(output, ec);
  fs::remove(output.string() + ".recovering", ec);
  fs::remove(output.string() + ".recovering.active", ec);
  try {
    const recorder::RecoverResult r = recorder::recover(input.string(), output.string());
    const long long back = read_messages(output.string(), false);
    if (back < 0) fuzz::fuzz_fail("recover wrote a file the strict reader rejects");
    if (static_cast<unsigned long long>(back) != r.messages)
      fuzz::fuzz_fail("recover counted " + std::to_string(r.messages) + " messages, its file holds " + std::to_string(back));
  } catch (const recorder::McapError& e) {
    fuzz::expect_names(e, "fuzz");
  }
  return 0;
}
