#include "async_counts.hpp"

#include <fstream>
#include <set>
#include <stdexcept>
#include <utility>

namespace tandem::app {

namespace fs = std::filesystem;

namespace {
fs::path counts_file(const fs::path& run_dir, const std::string& process) {
  return run_dir / "counts" / ("async-inputs-" + process + ".json");
}

/// Written beside and renamed, so that a reader never sees half a file.
void write_json_atomically(const fs::path& path, const nlohmann::json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open");
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not JSON: ") + e.what());
  }
}

uint64_t count_field(const nlohmann::json& j, const char* field) {
  const auto it = j.find(field);
  if (it == j.end() || !it->is_number_unsigned()) throw std::runtime_error(std::string("field '") + field + "' is not a count");
  return it->get<uint64_t>();
}
}  // namespace

nlohmann::json async_input_counts(const std::vector<runtime::InputStats>& inputs) {
  nlohmann::json by_input = nlohmann::json::array();
  uint64_t stale = 0, missed = 0, rejected = 0;
  std::set<std::pair<std::string, std::string>> readers_counted;
  for (const auto& in : inputs) {
    stale += in.stale_total;
    if (readers_counted.emplace(in.component, in.topic).second) {
      missed += static_cast<uint64_t>(in.deadline_missed_total);
      rejected += static_cast<uint64_t>(in.samples_rejected_total);
    }
    if (in.stale_total == 0 && in.deadline_missed_total == 0 && in.samples_rejected_total == 0) continue;
    nlohmann::json j = {{"component", in.component},
                        {"topic", in.topic},
                        {"stale_iterations", in.stale_total},
                        {"deadline_misses_of_reader", in.deadline_missed_total},
                        {"samples_rejected_by_reader", in.samples_rejected_total}};
    if (in.key) j["key"] = *in.key;
    by_input.push_back(j);
  }
  return {{"stale_iterations", stale}, {"deadline_misses", missed}, {"samples_rejected", rejected}, {"by_input", by_input}};
}

void write_async_input_counts(const fs::path& run_dir, const std::string& process, uint64_t run_id,
                              const std::vector<runtime::InputStats>& inputs) {
  fs::create_directories(run_dir / "counts");
  nlohmann::json j = async_input_counts(inputs);
  j["process"] = process;
  j["run_id"] = std::to_string(run_id);
  write_json_atomically(counts_file(run_dir, process), j);
}

nlohmann::json merge_async_input_counts_into_summary(const fs::path& run_dir, const Deployment& deploy, uint64_t run_id,
                                                     const std::string& merged_by) {
  const fs::path summary_path = run_dir / "summary.json";
  nlohmann::json summary = read_json(summary_path);
  nlohmann::json by_process = nlohmann::json::object(), missing = nlohmann::json::array(),
                 unreadable = nlohmann::json::object();
  uint64_t stale = 0, missed = 0, rejected = 0;
  for (const auto& p : deploy.processes) {
    const fs::path file = counts_file(run_dir, p.name);
    if (!fs::exists(file)) {
      missing.push_back(p.name);
      continue;
    }
    try {
      nlohmann::json j = read_json(file);
      if (!j.is_object() || j.value("run_id", std::string()) != std::to_string(run_id)) {
        missing.push_back(p.name);  // a file of an earlier run in the same directory
        continue;
      }
      const uint64_t s = count_field(j, "stale_iterations"), m = count_field(j, "deadline_misses"),
                     r = count_field(j, "samples_rejected");
      stale += s;
      missed += m;
      rejected += r;
      j.erase("process");
      j.erase("run_id");
      by_process[p.name] = j;
    } catch (const std::exception& e) {
      unreadable[p.name] = file.string() + ": " + e.what();
    }
  }
  summary["async_inputs"] = {{"stale_iterations", stale},
                             {"deadline_misses", missed},
                             {"samples_rejected", rejected},
                             {"by_process", by_process},
                             {"processes_missing", missing},
                             {"processes_unreadable", unreadable},
                             {"merged_by", merged_by}};
  write_json_atomically(summary_path, summary);
  return summary;
}

}  // namespace tandem::app
