// libFuzzer target: the campaign loader (load_campaign, as `tandem campaign` calls it), then the
// plan and each run's configuration over the base scenario's effective configuration. The input
// is a campaign file in scenarios/ of a mirror of the source tree (its "scenario" and "deploy"
// resolve as scenarios/wind-sweep.json's do). Oracle: a rejection is a ConfigError naming the
// file; an accepted campaign plans without error.
#include <string>

#include "fuzz_support.hpp"
#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/campaign.hpp"
#include "tandem/scenario/scenario.hpp"

using namespace tandem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const fuzz::Scratch scratch("campaign", "scenarios");
  static const std::string path = (scratch.root() / "scenarios" / "fuzz.json").string();
  fuzz::write_file(path, data, size);
  scenario::Campaign c;
  try {
    c = scenario::load_campaign(path);
  } catch (const config::ConfigError& e) {
    fuzz::expect_names(e, "fuzz.json");
    return 0;
  }
  const std::vector<scenario::CampaignRun> plan = scenario::campaign_plan(c);
  // The base scenario is a real file (or the input points at another file, which the scenario
  // target covers): only the campaign's own steps are under test here.
  nlohmann::json base;
  try {
    base = scenario::load_scenario(c.scenario_path).effective;
  } catch (const config::ConfigError&) {
    return 0;
  }
  for (std::size_t i = 0; i < plan.size() && i < 4; ++i) (void)scenario::campaign_run_config(c, base, plan[i]);
  std::vector<scenario::CampaignResult> results;
  for (const auto& r : plan) results.push_back({r, true, 1.0 + r.wind_km_h, 1, 0, 0, 0, 0, 0, ""});
  std::vector<scenario::Knee> knees;
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    std::vector<scenario::CampaignResult> series;
    for (const auto& r : results)
      if (r.run.series == s) series.push_back(r);
    knees.push_back(scenario::find_knee(series, c.knee_factor));
  }
  (void)scenario::campaign_markdown(c, results, knees);
  (void)scenario::campaign_svg(c, results, knees);
  (void)scenario::campaign_json(c, results, knees);
  return 0;
}
