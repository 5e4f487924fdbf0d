// `tandem info FILE`: what an MCAP recording holds (topics, message counts, time range,
// compression, metadata). A corrupt, truncated or foreign file gives an error naming the file
// and the offset, exit code 1.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "tandem/recorder/mcap.hpp"
#include "verb.hpp"

namespace tandem::app {

namespace {

std::string seconds(uint64_t ns) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << static_cast<double>(ns) * 1e-9;
  return s.str();
}

int print_info(const std::string& path, bool all_metadata) {
  const recorder::McapReader r = recorder::McapReader::open(path);
  const recorder::Statistics& st = r.statistics();
  std::map<std::string, uint64_t> compression;
  uint64_t stored = 0, raw = 0;
  for (const auto& c : r.chunks()) {
    ++compression[c.compression.empty() ? "none" : c.compression];
    stored += c.compressed_size;
    raw += c.uncompressed_size;
  }
  std::cout << "file:        " << path << " (" << r.file_size() << " bytes)\n"
            << "library:     " << r.library() << "\n"
            << "messages:    " << st.message_count << "\n"
            << "time range:  " << st.message_start_time << " .. " << st.message_end_time << " ns (" << seconds(st.message_end_time - st.message_start_time) << " s)\n"
            << "chunks:      " << r.chunks().size() << " (";
  bool first = true;
  for (const auto& [c, n] : compression) std::cout << (first ? "" : ", ") << n << " " << c, first = false;
  std::cout << "; " << raw << " bytes of records stored in " << stored << ")\n"
            << "topics:      " << r.channels().size() << "\n";
  for (const auto& [id, c] : r.channels()) {
    const auto it = st.channel_message_counts.find(id);
    const auto s = r.schemas().find(c.schema_id);
    std::cout << "  " << std::left << std::setw(30) << c.topic << std::right << std::setw(10)
              << (it == st.channel_message_counts.end() ? 0 : it->second) << "  "
              << (s == r.schemas().end() ? "(no schema)" : s->second.name + " [" + s->second.encoding + "]") << "  "
              << c.message_encoding << "\n";
  }
  std::cout << "metadata:    " << r.metadata().size() << " records\n";
  for (const auto& m : r.metadata()) {
    std::cout << "  " << m.name << "\n";
    for (const auto& [k, v] : m.values) {
      const bool long_value = v.size() > 100 && !all_metadata;
      std::cout << "    " << k << " = " << (long_value ? v.substr(0, 100) + "... (" + std::to_string(v.size()) + " bytes)" : v) << "\n";
    }
  }
  return 0;
}

}  // namespace

Verb add_info_verb(CLI::App& app) {
  struct State {
    std::string file;
    bool all = false;
  };
  auto s = std::make_shared<State>();
  auto* cmd = app.add_subcommand("info", "print what an MCAP recording holds: topics, counts, time range, compression, metadata");
  cmd->add_option("FILE", s->file, "the .mcap file")->required();
  cmd->add_flag("--full", s->all, "print long metadata values (the run configuration) in full");
  return {cmd, [s] {
            try {
              return print_info(s->file, s->all);
            } catch (const recorder::McapError& e) {
              std::cerr << "info: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace tandem::app
