// libFuzzer target: the campaign loader (load_campaign, as `tandem campaign` calls it), then the
// points, their point.json round trip, each point's configuration over the base scenario's
// effective configuration, and the aggregate outputs. The input
// is a campaign file in scenarios/ of a mirror of the source tree (its "scenario" and "deploy"
// resolve as scenarios/wind-sweep.json's do). Oracle: a rejection is a ConfigError naming the
// file; an accepted campaign expands, aggregates and writes its outputs without error.
#include <algorithm>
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
  // The points (grid values and seeded draws) and their outputs: every step of the campaign
  // model that needs no run. A point count beyond what a test can expand is left to the
  // loader's own limits; the first points stand for the rest.
  const std::size_t n = std::min<std::size_t>(c.point_count(), 64);
  std::vector<scenario::PointResult> results;
  for (std::size_t i = 0; i < n; ++i) {
    const scenario::CampaignPoint point = scenario::campaign_point(c, i);
    (void)scenario::point_variables(c, point);
    scenario::PointResult written = scenario::point_result_failed(point, "not run");
    written.completed = i % 3 != 0;
    if (written.completed) written.failure.clear();
    written.measures.assign(c.measures.size(), std::optional<double>(1.0 + static_cast<double>(i)));
    // point.json as collect reads it (the failure predicate evaluated over the measures), and then
    // a fixed point: what collect reads back and writes again is the same record.
    scenario::PointResult r = scenario::point_result_from_json(c, point, scenario::point_result_json(c, written));
    const nlohmann::json j = scenario::point_result_json(c, r);
    if (scenario::point_result_json(c, scenario::point_result_from_json(c, point, j)) != j)
      fuzz::fuzz_fail("point.json of point " + std::to_string(i) + " does not read back to itself");
    results.push_back(std::move(r));
  }
  nlohmann::json base;
  try {
    base = scenario::campaign_base_config(c);
  } catch (const config::ConfigError& e) {
    fuzz::expect_names(e, "fuzz.json");
    return 0;
  }
  for (std::size_t i = 0; i < n && i < 4; ++i) {
    try {
      (void)scenario::campaign_point_config(c, base, results[i].point);
    } catch (const config::ConfigError& e) {
      fuzz::expect_names(e, "fuzz.json");
    }
  }
  const scenario::CampaignSummary summary = scenario::summarize_campaign(c, results);
  (void)scenario::campaign_markdown(c, results, summary);
  (void)scenario::campaign_svg(c, results, summary);
  (void)scenario::campaign_json(c, results, summary);
  return 0;
}
