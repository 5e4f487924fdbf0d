// A campaign's results directory, which every engine of `tandem campaign` shares:
//   DIR/campaign-input.json        the campaign file (absolute) and the quick-run overrides;
//                                  run-point and collect take the campaign from it
//   DIR/points/pNNNN/scenario.json the point's configuration (checked before any run starts)
//   DIR/points/pNNNN/...           its run (summary.json, timeseries.csv, ...)
//   DIR/points/pNNNN/point.json    its result: parameters, measures, final digest, or why none
//   DIR/points/pNNNN/timing.json   how long it took and where (kept out of the outputs)
//   DIR/campaign.{json,md,svg}     the aggregation of every point.json (collect_campaign)
//   DIR/slurm/                     the Slurm engine's scripts, point lists, job ids and logs
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tandem/scenario/campaign.hpp"

namespace tandem::app {

struct CampaignInput {
  std::string file;   // absolute (what run-point is given, from any directory)
  std::string shown;  // as the user gave it (what the outputs show)
  scenario::CampaignOverrides overrides;
};

/// The campaign of a run: loaded and checked (every point's configuration too when
/// `check_points`), with its base configuration.
struct LoadedCampaign {
  CampaignInput input;
  scenario::Campaign campaign;
  nlohmann::json base;
};
LoadedCampaign load_campaign_input(const CampaignInput& in);

std::filesystem::path point_dir(const std::filesystem::path& out, const scenario::CampaignPoint& p);
/// Writes DIR/campaign-input.json, or checks that the one there names the same campaign and
/// overrides (one directory holds one campaign's points).
void bind_campaign_dir(const std::filesystem::path& out, const CampaignInput& in);
CampaignInput read_campaign_dir(const std::filesystem::path& out);
/// Writes every point's scenario.json, each checked by the scenario loader, before any run.
void write_point_configs(const LoadedCampaign& lc, const std::filesystem::path& out);

/// The point's point.json, if there is one and it is this campaign's point.
std::optional<scenario::PointResult> read_point_result(const scenario::Campaign& c, const std::filesystem::path& out,
                                                       const scenario::CampaignPoint& p);
void write_point_result(const scenario::Campaign& c, const std::filesystem::path& out, const scenario::PointResult& r);
void write_json_file_atomically(const std::filesystem::path& path, const nlohmann::json& j);

/// `tandem campaign run-point`: runs one point here (in this process for a one-process
/// deployment) and writes its point.json. 0 when the run completed, 2 when it did not, 1 on an
/// error before the run.
int run_campaign_point(const CampaignInput& in, const std::filesystem::path& out, std::size_t index);

/// `tandem campaign collect`: every point.json to campaign.{json,md,svg}. `missing` lists the
/// points without a completed run. Returns 0 when every point completed, 2 otherwise.
int collect_campaign(const std::filesystem::path& out, bool print, std::vector<std::size_t>* missing = nullptr);

struct SlurmOptions {
  std::optional<std::string> partition, time;
  uint32_t cpus_per_task = 1;
  std::optional<uint32_t> array_max;       // at most this many tasks at once (%MAX)
  std::optional<uint32_t> max_array_size;  // default: the cluster's MaxArraySize (scontrol), else 1001
  std::vector<std::string> sbatch_args;
  bool dry_run = false;
  bool resubmit_failed = false;
};
/// `tandem campaign FILE --executor slurm`: a job array over the points without a result (packed
/// to fit MaxArraySize) and a collect job after it (afterok); with dry_run only the scripts.
int submit_campaign_to_slurm(const LoadedCampaign& lc, const std::filesystem::path& out, const SlurmOptions& o);

}  // namespace tandem::app
