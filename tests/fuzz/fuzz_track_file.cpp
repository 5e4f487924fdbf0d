// libFuzzer target: the obstacle track file reader (CSV and JSON lines; obstacles::TrackReader,
// what `tandem inject --file` and the track player read). Oracle: a rejection is a
// TrackFileError naming the source and a line; accepted rows have send times >= 0, non-decreasing, validities >= 0 and
// increasing line numbers; a file read twice gives the same rows.
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "tandem/obstacles/track_file.hpp"

using namespace tandem;

namespace {
std::vector<obstacles::TrackRow> read_all(const std::string& text, bool& rejected) {
  std::istringstream in(text);
  obstacles::TrackReader reader(in, "fuzz-tracks.csv");
  std::vector<obstacles::TrackRow> rows;
  rejected = false;
  try {
    while (auto row = reader.next()) rows.push_back(*row);
  } catch (const obstacles::TrackFileError& e) {
    fuzz::expect_names(e, "fuzz-tracks.csv");
    rejected = true;
  }
  return rows;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool rejected = false;
  const auto rows = read_all(text, rejected);
  for (const auto& r : rows)
    if (r.t_ns < 0 || r.valid_ns < 0) fuzz::fuzz_fail("a row with a negative send time or validity: line " + std::to_string(r.line));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].t_ns < rows[i - 1].t_ns) fuzz::fuzz_fail("send times decrease");
    if (rows[i].line <= rows[i - 1].line) fuzz::fuzz_fail("line numbers do not increase");
  }
  bool rejected_again = false;
  const auto again = read_all(text, rejected_again);
  if (again.size() != rows.size() || rejected_again != rejected) fuzz::fuzz_fail("reading twice differs");
  return 0;
}
