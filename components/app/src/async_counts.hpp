// The async input counts of every process of a run: the summary counts the deadline misses,
// stale and rejected samples of every process. Each process of an async run writes its own
// file when its run ends, as the recorder's producers do with counts/written-<process>.json:
//   RUN_DIR/counts/async-inputs-<process>.json
// and whoever writes the final summary merges them into summary.json's "async_inputs", per
// process and in total: the monitor's process at its end (with the files there by then), and
// tandem launch again after every process of its host ended. A process of the deployment
// without a file (not ended yet, killed, on another host) is listed in "processes_missing",
// so the totals never pretend to cover it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "deployment.hpp"
#include "tandem/runtime/executor.hpp"

namespace tandem::app {

/// One process's counts: per input slot with anything to report, and in total. Stale
/// iterations are per slot; deadline misses and rejected samples are figures of the topic's
/// reader (all keys together), so the totals count each (component, topic) reader once.
nlohmann::json async_input_counts(const std::vector<runtime::InputStats>& inputs);

/// Writes RUN_DIR/counts/async-inputs-PROCESS.json (with the run id, so that a later run in the
/// same directory never merges an earlier run's file).
void write_async_input_counts(const std::filesystem::path& run_dir, const std::string& process, uint64_t run_id,
                              const std::vector<runtime::InputStats>& inputs);

/// Merges the files of the deployment's processes (of this run id) into summary.json's
/// "async_inputs" and returns the updated summary. `merged_by` says who merged ("the monitor's
/// process", "tandem launch"). A file that cannot be read is named with its error under
/// "processes_unreadable" and left out of the totals.
nlohmann::json merge_async_input_counts_into_summary(const std::filesystem::path& run_dir, const Deployment& deploy,
                                                     uint64_t run_id, const std::string& merged_by);

}  // namespace tandem::app
