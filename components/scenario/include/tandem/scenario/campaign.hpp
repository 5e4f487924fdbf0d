// Campaigns (scenarios/wind-sweep.json): many runs of one scenario that differ in a few values,
// and what is measured across them. Plain data and pure functions: the loader is as strict as
// the scenario's (an unknown key, a missing key, a wrong type or a bad value names the file
// and the JSON path); `tandem campaign` (components/app/src/verb_campaign.cpp) runs the plan.
//
// The wind-tolerance campaign of the paper's Section 6 ("the tracking errors are large when
// the wind speed is greater than 40 km/h ... increasing the payload mass ... up to 60 km/h"):
// every run is the base scenario with a constant wind at one level and one payload mass.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tandem::scenario {

struct CampaignSeries {
  std::string label;             // "payload 1.5 kg (Table 1)"
  double payload_mass_kg = 1.5;  // [kg] $.payload.mass_kg of every run of the series
};

struct Campaign {
  std::string file;
  std::string name;
  std::string scenario_path;                   // base scenario, resolved against the campaign file
  std::string deploy_path;                     // deployment of every run, likewise
  std::optional<double> duration_s;            // replaces the scenario's duration
  Eigen::Vector3d wind_direction_world = Eigen::Vector3d::UnitX();  // unit vector
  std::vector<double> wind_speeds_km_h;        // strictly increasing, >= 7 levels make a curve
  bool keep_scenario_wind = false;             // false: the scenario's wind windows are removed
  std::vector<CampaignSeries> series;
  std::vector<std::string> overrides;          // `--set` for every run (e.g. "obstacles=[]")
  double knee_factor = 2.0;                    // knee: where the RMS first reaches factor x calm
  std::string dds = "local";                   // local | cyclonedds | fastdds
  uint32_t domain_base = 0;                    // DDS runs: run i gets domain domain_base + i
  uint32_t workers = 2;                        // runs at once
  double run_timeout_s = 1800;                 // a run still going after this is killed (failed)
};

/// One run of the plan: which series and wind level, and its directory name.
struct CampaignRun {
  std::size_t index = 0;
  std::size_t series = 0;
  double wind_km_h = 0;
  std::string name;  // "s1-w040" (series 1, 40 km/h): sorts in plan order
};

Campaign load_campaign(const std::string& path);
/// Every (series, wind) pair, series by series, winds increasing.
std::vector<CampaignRun> campaign_plan(const Campaign& c);
/// The effective configuration of one run: the base scenario's, with the wind and mass set.
/// Loads to a scenario (parse_scenario) without file references.
nlohmann::json campaign_run_config(const Campaign& c, const nlohmann::json& base_effective, const CampaignRun& r);

/// Result of one run: the payload tracking RMS after 20 s (3-D norm of the per-axis RMS), or
/// the reason it failed.
struct CampaignResult {
  CampaignRun run;
  bool ok = false;
  double rms_m = 0, rms_x_m = 0, rms_y_m = 0, rms_z_m = 0;
  double d_min_m = 0, d_max_m = 0;  // after 20 s
  double wall_s = 0;
  std::string failure;
};

/// Where a series' tracking RMS first reaches `factor` times its calm value (the lowest wind
/// level), interpolated linearly between the two levels around it; nullopt if it never does
/// within the levels run (or the calm run failed). A failed run counts as "large error": the
/// knee is then at most that level.
struct Knee {
  std::optional<double> wind_km_h;
  double calm_rms_m = 0;
  std::string note;  // how it was found
};
Knee find_knee(const std::vector<CampaignResult>& series_results, double factor);

/// The table (Markdown), the plot (SVG: RMS against wind speed, one line per series, the
/// paper's 40 km/h and each knee marked) and everything as JSON.
std::string campaign_markdown(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees);
std::string campaign_svg(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees);
nlohmann::json campaign_json(const Campaign& c, const std::vector<CampaignResult>& results, const std::vector<Knee>& knees);

}  // namespace tandem::scenario
