// The async input counts of every process (components/app/src/async_counts.hpp): per-reader
// totals, and the merge into the summary with missing, foreign and broken files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "async_counts.hpp"
#include "deployment.hpp"
#include "tandem/app/builtin_components.hpp"

namespace fs = std::filesystem;
using tandem::runtime::InputStats;

namespace {
const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";

InputStats stats(const std::string& component, const std::string& topic, std::optional<uint32_t> key, uint64_t stale,
                 int32_t missed, int32_t rejected) {
  InputStats s;
  s.component = component;
  s.topic = topic;
  s.key = key;
  s.stale_total = stale;
  s.deadline_missed_total = missed;
  s.samples_rejected_total = rejected;
  return s;
}
}  // namespace

TEST(AsyncCounts, ReaderFiguresCountOncePerReaderStaleOncePerSlot) {
  // Two slots (keys 1, 2) of one reader report the reader's deadline misses twice; the totals
  // must count them once, while stale iterations are the slots' own.
  const auto j = tandem::app::async_input_counts({stats("cable", "tandem/vehicle_state", 1, 10, 7, 1),
                                                  stats("cable", "tandem/vehicle_state", 2, 20, 7, 1),
                                                  stats("cable", "tandem/wind_field", std::nullopt, 0, 0, 0),
                                                  stats("monitor", "tandem/vehicle_state", 1, 5, 3, 0)});
  EXPECT_EQ(j.at("stale_iterations"), 35u);
  EXPECT_EQ(j.at("deadline_misses"), 10u);
  EXPECT_EQ(j.at("samples_rejected"), 1u);
  EXPECT_EQ(j.at("by_input").size(), 3u);  // the quiet wind input is left out
}

TEST(AsyncCounts, MergeNamesMissingForeignAndBrokenFiles) {
  tandem::app::register_builtin_components();
  const tandem::app::Deployment d = tandem::app::load_deployment(kSrc + "/deploy/per-component.json");
  const fs::path dir = fs::temp_directory_path() / ("tandem-async-counts-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << R"({"scenario": "x"})";
  tandem::app::write_async_input_counts(dir, "heli1", 42, {stats("heli1", "tandem/hook_state", 1, 4, 2, 0)});
  tandem::app::write_async_input_counts(dir, "cable", 42, {stats("cable", "tandem/vehicle_state", 1, 6, 1, 3)});
  tandem::app::write_async_input_counts(dir, "heli2", 41, {stats("heli2", "tandem/hook_state", 2, 100, 100, 100)});
  std::ofstream(dir / "counts" / "async-inputs-monitor.json") << "{ not json";
  const auto s = tandem::app::merge_async_input_counts_into_summary(dir, d, 42, "test");
  const auto& ai = s.at("async_inputs");
  EXPECT_EQ(ai.at("stale_iterations"), 10u);
  EXPECT_EQ(ai.at("deadline_misses"), 3u);
  EXPECT_EQ(ai.at("samples_rejected"), 3u);
  EXPECT_EQ(ai.at("by_process").size(), 2u);
  EXPECT_EQ(ai.at("by_process").at("heli1").at("stale_iterations"), 4u);
  // heli2's file is of run 41: an earlier run in the same directory, never merged.
  const auto& missing = ai.at("processes_missing");
  EXPECT_NE(std::find(missing.begin(), missing.end(), "heli2"), missing.end());
  EXPECT_NE(std::find(missing.begin(), missing.end(), "controller"), missing.end());
  EXPECT_EQ(missing.size(), 5u);  // controller, heli2, mission, obstacles, wind
  // The broken file is named with its path.
  const std::string why = ai.at("processes_unreadable").at("monitor");
  EXPECT_NE(why.find("async-inputs-monitor.json"), std::string::npos) << why;
  // The summary file holds the merge, with what was there before.
  std::ifstream f(dir / "summary.json");
  const auto on_disk = nlohmann::json::parse(f);
  EXPECT_EQ(on_disk.at("scenario"), "x");
  EXPECT_EQ(on_disk.at("async_inputs"), ai);
  fs::remove_all(dir);
}
