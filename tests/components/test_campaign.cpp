// The campaign model: strict loading of scenarios/wind-sweep.json (errors name the file and
// JSON path), the plan and each run's configuration, and the knee of a series.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/campaign.hpp"
#include "tandem/scenario/scenario.hpp"

namespace {

const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";
const std::string kSweep = kSrc + "/scenarios/wind-sweep.json";

std::string campaign_error(const nlohmann::json& j) {
  const std::string path = kSrc + "/scenarios/.test-campaign-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << j.dump(2);
  std::string msg;
  try {
    tandem::scenario::load_campaign(path);
  } catch (const std::exception& e) {
    msg = e.what();
  }
  std::filesystem::remove(path);
  EXPECT_NE(msg.find(".test-campaign-"), std::string::npos) << "error does not name the file: " << msg;
  return msg;
}

tandem::scenario::CampaignResult result(std::size_t series, double wind, double rms, bool ok = true) {
  tandem::scenario::CampaignResult r;
  r.run.series = series;
  r.run.wind_km_h = wind;
  r.ok = ok;
  r.rms_m = rms;
  if (!ok) r.failure = "exited with code 2";
  return r;
}

}  // namespace

TEST(Campaign, WindSweepLoadsAndPlans) {
  const auto c = tandem::scenario::load_campaign(kSweep);
  EXPECT_GE(c.wind_speeds_km_h.size(), 7u);
  EXPECT_EQ(c.wind_speeds_km_h.front(), 0.0);
  EXPECT_EQ(c.wind_speeds_km_h.back(), 60.0);
  ASSERT_EQ(c.series.size(), 2u);
  EXPECT_GT(c.series[1].payload_mass_kg, c.series[0].payload_mass_kg);
  const auto plan = tandem::scenario::campaign_plan(c);
  EXPECT_EQ(plan.size(), 2 * c.wind_speeds_km_h.size());
  // Each run's configuration loads as a scenario, with the wind and the mass it names.
  const auto base = tandem::scenario::load_scenario(c.scenario_path).effective;
  const auto& r = plan.back();  // heavier payload, 60 km/h
  const auto s = tandem::scenario::parse_scenario(tandem::scenario::campaign_run_config(c, base, r), "run");
  EXPECT_NEAR(s.wind.at(Eigen::Vector3d::Zero(), 0).x(), 60.0 / 3.6, 1e-12);
  EXPECT_NEAR(s.wind.at(Eigen::Vector3d::Zero(), 50'000'000'000).x(), 60.0 / 3.6, 1e-12);  // the gust is removed
  EXPECT_EQ(*s.payload_mass_kg, c.series[1].payload_mass_kg);
  EXPECT_EQ(s.effective["cable"]["payload_mass_kg"].get<double>(), c.series[1].payload_mass_kg);
}

TEST(Campaign, ErrorsNameTheKey) {
  auto j = tandem::config::read_json_file(kSweep);
  j["wind_speeds_km_h"] = {0, 20, 10};
  EXPECT_NE(campaign_error(j).find("$.wind_speeds_km_h[2]: wind speeds must increase strictly"), std::string::npos);
  j = tandem::config::read_json_file(kSweep);
  j["series"][1]["payload_mass_kg"] = -3;
  EXPECT_NE(campaign_error(j).find("$.series[1].payload_mass_kg"), std::string::npos);
  j = tandem::config::read_json_file(kSweep);
  j["workerz"] = 2;
  EXPECT_NE(campaign_error(j).find("$.workerz: unknown key"), std::string::npos);
  j = tandem::config::read_json_file(kSweep);
  j["scenario"] = "no-such.json";
  EXPECT_NE(campaign_error(j).find("$.scenario: no such file"), std::string::npos);
  j = tandem::config::read_json_file(kSweep);
  j["dds"] = "zenoh";
  EXPECT_NE(campaign_error(j).find("$.dds"), std::string::npos);
  j = tandem::config::read_json_file(kSweep);
  j["wind_direction_world"] = {0, 0, 0};
  EXPECT_NE(campaign_error(j).find("$.wind_direction_world: must not be the zero vector"), std::string::npos);
}

TEST(Campaign, KneeInterpolatesWhereTheRmsDoubles) {
  // Calm 0.5 m; doubles (1.0 m) between 20 (0.8 m) and 30 km/h (1.6 m): 20 + 10 * 0.2 / 0.8.
  const auto k = tandem::scenario::find_knee({result(0, 0, 0.5), result(0, 10, 0.6), result(0, 20, 0.8), result(0, 30, 1.6)}, 2.0);
  ASSERT_TRUE(k.wind_km_h);
  EXPECT_NEAR(*k.wind_km_h, 22.5, 1e-12);
  EXPECT_DOUBLE_EQ(k.calm_rms_m, 0.5);
}

TEST(Campaign, KneeAbsentOrAtAFailedRun) {
  const auto none = tandem::scenario::find_knee({result(0, 0, 0.5), result(0, 30, 0.9)}, 2.0);
  EXPECT_FALSE(none.wind_km_h);
  EXPECT_NE(none.note.find("stays below"), std::string::npos);
  const auto failed = tandem::scenario::find_knee({result(0, 0, 0.5), result(0, 30, 0.6), result(0, 40, 0, false)}, 2.0);
  ASSERT_TRUE(failed.wind_km_h);
  EXPECT_EQ(*failed.wind_km_h, 40.0);
  EXPECT_NE(failed.note.find("failed"), std::string::npos);
  const auto calm_failed = tandem::scenario::find_knee({result(0, 0, 0, false), result(0, 30, 0.6)}, 2.0);
  EXPECT_FALSE(calm_failed.wind_km_h);
}
