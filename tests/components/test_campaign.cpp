// The campaign model (tandem/scenario/campaign.hpp): strict loading (errors name the file and
// the JSON path; paths the scenario does not have are errors before any run), the points (grid
// order, seeds, draws that depend on the point alone), the expressions, the measures from a
// summary, the failure predicate, the aggregation and the knee.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "tandem/common/json_reader.hpp"
#include "tandem/scenario/campaign.hpp"
#include "tandem/scenario/scenario.hpp"

namespace {

namespace sc = tandem::scenario;
const std::string kSrc = std::getenv("TANDEM_SOURCE_DIR") ? std::getenv("TANDEM_SOURCE_DIR") : ".";
const std::string kSweep = kSrc + "/scenarios/wind-sweep.json";
const std::string kGusts = kSrc + "/scenarios/gust-monte-carlo.json";

nlohmann::json sweep_json() { return tandem::config::read_json_file(kSweep); }

/// Loads a campaign from JSON (written next to the scenarios, whose paths it names) and, with
/// `base`, checks its paths against the scenario too; returns the error message ("" if none).
std::string campaign_error(const nlohmann::json& j, bool base = false) {
  const std::string path = kSrc + "/scenarios/.test-campaign-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << j.dump(2);
  std::string msg;
  try {
    const auto c = sc::load_campaign(path);
    if (base) sc::campaign_base_config(c);
  } catch (const std::exception& e) {
    msg = e.what();
  }
  std::filesystem::remove(path);
  if (!msg.empty()) {
    EXPECT_NE(msg.find(".test-campaign-"), std::string::npos) << "error does not name the file: " << msg;
  }
  return msg;
}

sc::Campaign load_json(const nlohmann::json& j) {
  const std::string path = kSrc + "/scenarios/.test-campaign-ok-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << j.dump(2);
  struct Remove {
    std::string p;
    ~Remove() { std::filesystem::remove(p); }
  } remove{path};
  return sc::load_campaign(path);
}

/// A summary.json with the figures the wind sweep measures.
nlohmann::json summary(double x, double y, double z, const std::string& exit = "done") {
  return {{"exit", exit},
          {"final_digest", "00000000000000ab"},
          {"payload_tracking_rms_m", {{"after_20_s", {{"x", x}, {"y", y}, {"z", z}}}}},
          {"distance_d_m", {{"after_20_s", {{"min", 3.1}, {"max", 4.9}}}}}};
}

}  // namespace

TEST(Campaign, WindSweepPointsAndConfigs) {
  const auto c = sc::load_campaign(kSweep);
  ASSERT_EQ(c.parameters.size(), 2u);
  EXPECT_EQ(c.samples, 1u);
  EXPECT_EQ(c.point_count(), 26u);
  const auto points = sc::campaign_points(c);
  // The first parameter (payload) varies slowest: points 0..12 are 1.5 kg, 0 .. 60 km/h.
  EXPECT_EQ(points[0].values[0].get<double>(), 1.5);
  EXPECT_EQ(points[12].values[1].get<double>(), 60.0);
  EXPECT_EQ(points[13].values[0].get<double>(), 3.0);
  EXPECT_EQ(points[13].values[1].get<double>(), 0.0);
  EXPECT_EQ(points[25].name, "p0025");
  // The point's configuration loads as a scenario, with the wind and the mass it names (the
  // wind in m/s as the earlier engine computed it: km/h * (1000 / 3600), bit for bit).
  const auto base = sc::campaign_base_config(c);
  const auto s = sc::parse_scenario(sc::campaign_point_config(c, base, points[25]), "point");
  const double w = 60.0 * (1000.0 / 3600.0);
  EXPECT_EQ(s.wind_constant_world_m_s.x(), w);
  EXPECT_EQ(s.wind.at(Eigen::Vector3d::Zero(), 50'000'000'000).x(), w);  // the gust window is removed
  EXPECT_EQ(*s.payload_mass_kg, 3.0);
  EXPECT_EQ(s.effective["cable"]["payload_mass_kg"].get<double>(), 3.0);
}

TEST(Campaign, SeedsAndDrawsDependOnThePointAlone) {
  const auto c = sc::load_campaign(kGusts);
  EXPECT_EQ(c.point_count(), 200u);
  const auto all = sc::campaign_points(c);
  std::set<uint64_t> seeds;
  for (const auto& p : all) {
    seeds.insert(p.seed);
    EXPECT_EQ(p.seed, sc::point_seed(c.seed, p.index));
    EXPECT_LT(p.seed, uint64_t(1) << 63);
    const double onset = p.values[0].get<double>(), strength = p.values[3].get<double>();
    EXPECT_GE(onset, 20.0);
    EXPECT_LT(onset, 200.0);
    EXPECT_GE(strength, 0.0);
    EXPECT_LT(strength, 45.0);
  }
  EXPECT_EQ(seeds.size(), all.size());
  // Point 137 computed alone equals point 137 of the whole list; other samples do not move it.
  const auto alone = sc::campaign_point(c, 137);
  EXPECT_EQ(alone.values, all[137].values);
  sc::CampaignOverrides few;
  few.samples = 150;
  const auto c150 = sc::load_campaign(kGusts, few);
  EXPECT_EQ(sc::campaign_point(c150, 137).values, alone.values);
  // Another campaign seed: other draws.
  auto j = tandem::config::read_json_file(kGusts);
  j["seed"] = 7;
  const auto other = load_json(j);
  EXPECT_NE(sc::campaign_point(other, 137).values, alone.values);
  // The draws are spread over their ranges (a mean near the middle of the uniform range).
  double mean = 0;
  for (const auto& p : all) mean += p.values[2].get<double>() / all.size();
  EXPECT_NEAR(mean, 180.0, 30.0);
  // Each point's configuration has its gust and its own scenario seed.
  const auto base = sc::campaign_base_config(c);
  const auto e = sc::campaign_point_config(c, base, all[5]);
  const auto s = sc::parse_scenario(e, "point");
  EXPECT_EQ(s.seed, all[5].seed);
  ASSERT_EQ(s.wind.windows.size(), 1u);
  const double v = all[5].values[3].get<double>() * (1000.0 / 3600.0);
  EXPECT_NEAR(s.wind.windows[0].v_world_m_s.norm(), v, 1e-12);
  EXPECT_EQ(s.wind.windows[0].t_start_ns, std::llround(all[5].values[0].get<double>() * 1e9));
}

TEST(Campaign, Expressions) {
  const std::map<std::string, double> v = {{"a", 2.0}, {"b", 3.0}};
  const auto e = [&](const std::string& t) { return sc::Expression::parse(t, {"a", "b"}).eval(v); };
  EXPECT_EQ(e("a + b * 2"), 8.0);
  EXPECT_EQ(e("(a + b) * 2"), 10.0);
  EXPECT_EQ(e("-a ^ 2"), -4.0);
  EXPECT_EQ(e("2 ^ 3 ^ 2"), 512.0);
  EXPECT_EQ(e("a < b && b <= 3 || 0"), 1.0);
  EXPECT_EQ(e("!(a != 2)"), 1.0);
  EXPECT_DOUBLE_EQ(e("hypot(a, b)"), std::sqrt(13.0));
  EXPECT_DOUBLE_EQ(e("cos(pi)"), -1.0);
  EXPECT_EQ(e("isnan(sqrt(-1))"), 1.0);
  for (const char* bad : {"a +", "c + 1", "foo(1)", "min(1)", "(a", "a b", "1 +* 2"})
    EXPECT_THROW(sc::Expression::parse(bad, {"a", "b"}), std::invalid_argument) << bad;
  try {
    sc::Expression::parse("a + nope", {"a"});
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("character 5"), std::string::npos) << x.what();
    EXPECT_NE(std::string(x.what()).find("'nope'"), std::string::npos) << x.what();
  }
}

TEST(Campaign, StrictErrorsNameFileAndPath) {
  auto j = sweep_json();
  j["bogus"] = 1;
  EXPECT_NE(campaign_error(j).find("$.bogus"), std::string::npos);
  j = sweep_json();
  j["parameters"][1]["linspace"] = {0, 1, 3};
  EXPECT_NE(campaign_error(j).find("$.parameters[1]"), std::string::npos);
  j = sweep_json();
  j["parameters"][1]["values"] = nlohmann::json::array();
  EXPECT_NE(campaign_error(j).find("$.parameters[1].values"), std::string::npos);
  j = sweep_json();
  j["parameters"][0]["labels"] = nlohmann::json::array({"one"});
  EXPECT_NE(campaign_error(j).find("$.parameters[0].labels"), std::string::npos);
  j = sweep_json();
  j["parameters"][1]["name"] = "payload_kg";
  EXPECT_NE(campaign_error(j).find("$.parameters[1].name"), std::string::npos);
  j = sweep_json();
  j["set"]["wind.constant_v_world_m_s"][0] = "=wind_kmh / 3.6";
  {
    const auto m = campaign_error(j);
    EXPECT_NE(m.find("$.set.wind.constant_v_world_m_s[0]"), std::string::npos) << m;
    EXPECT_NE(m.find("'wind_kmh'"), std::string::npos) << m;
  }
  j = sweep_json();
  j["measures"][3]["expr"] = "sqrt(rms_q)";
  EXPECT_NE(campaign_error(j).find("$.measures[3].expr"), std::string::npos);
  j = sweep_json();
  j["measures"][0]["format"] = "%s";
  EXPECT_NE(campaign_error(j).find("$.measures[0].format"), std::string::npos);
  j = sweep_json();
  j["knee"]["along"] = "payload";
  EXPECT_NE(campaign_error(j).find("$.knee.along"), std::string::npos);
  j = sweep_json();
  j["parameters"][1] = {{"name", "w"}, {"uniform", {0, 10}}};
  EXPECT_NE(campaign_error(j).find("$.samples"), std::string::npos);  // distributions need samples
  j = sweep_json();
  j["parameters"][1] = {{"name", "w"}, {"uniform", {10, 0}}, {"values", {1}}};
  EXPECT_NE(campaign_error(j).find("$.parameters[1]"), std::string::npos);
  // Paths the scenario does not have: errors before any run, naming the campaign's JSON path.
  j = sweep_json();
  j["parameters"][0]["path"] = "payload.mass_lbs";
  {
    const auto m = campaign_error(j, true);
    EXPECT_NE(m.find("$.parameters[0].path"), std::string::npos) << m;
    EXPECT_NE(m.find("mass_lbs"), std::string::npos) << m;
  }
  j = sweep_json();
  j["set"]["wind.gusts"] = 1;
  EXPECT_NE(campaign_error(j, true).find("$.set.wind.gusts"), std::string::npos);
  j = sweep_json();
  j["point_seed_path"] = "seeds";
  EXPECT_NE(campaign_error(j, true).find("$.point_seed_path"), std::string::npos);
}

TEST(Campaign, MeasuresPredicateAndAggregation) {
  auto j = sweep_json();
  j["failed_when"] = {{"expr", "rms_m > 10"}, {"note", "payload lost"}};
  const auto c = load_json(j);
  const auto points = sc::campaign_points(c);
  std::vector<sc::PointResult> rs;
  for (const auto& p : points) {
    // Series 1 grows with the wind level; series 2 stays flat; 60 km/h of series 1 aborted.
    const std::size_t level = p.index % 13;
    const double x = p.index < 13 ? 1.0 + 0.5 * level : 1.0;
    if (p.index == 12) {
      EXPECT_THROW(sc::point_result_from_summary(c, p, summary(x, 0, 0, "aborted")), std::runtime_error);
      rs.push_back(sc::point_result_failed(p, "the run was aborted"));
      continue;
    }
    rs.push_back(sc::point_result_from_summary(c, p, summary(x, 0, 0)));
  }
  EXPECT_EQ(*rs[3].measures[3], 2.5);  // rms_m = sqrt(x^2) from the summary's x
  EXPECT_EQ(*rs[3].measures[4], 3.1);
  EXPECT_EQ(rs[3].final_digest, "00000000000000ab");
  // Level 10 (50 km/h): rms 6.0; levels are 0..45 step 5, 50, 55, 60.
  EXPECT_FALSE(rs[10].failed());
  // The predicate: x = 1 + 0.5 * level > 10 never within levels 0..11; force one.
  auto big = sc::point_result_from_summary(c, points[14], summary(11.0, 0, 0));
  EXPECT_TRUE(big.predicate_failed);
  EXPECT_TRUE(big.failed());
  EXPECT_TRUE(big.completed);
  // point.json round trip.
  const auto back = sc::point_result_from_json(c, points[14], sc::point_result_json(c, big));
  EXPECT_EQ(sc::point_result_json(c, back), sc::point_result_json(c, big));
  EXPECT_THROW(sc::point_result_from_json(c, points[15], sc::point_result_json(c, big)), std::runtime_error);
  // A point without a result round-trips too (its measures all null).
  const auto none = sc::point_result_failed(points[4], "killed after the run timeout of 1 s");
  const auto none_back = sc::point_result_from_json(c, points[4], sc::point_result_json(c, none));
  EXPECT_FALSE(none_back.completed);
  EXPECT_EQ(none_back.failure, none.failure);
  EXPECT_EQ(sc::point_result_json(c, none_back), sc::point_result_json(c, none));

  const auto s = sc::summarize_campaign(c, rs);
  EXPECT_EQ(s.points, 26u);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_EQ(s.aborted, 1u);
  ASSERT_EQ(s.knees.size(), 2u);
  // Series 1: 2 x 1.0 reached at level 2 (rms 2.0 at 10 km/h exactly).
  ASSERT_TRUE(s.knees[0].at);
  EXPECT_DOUBLE_EQ(*s.knees[0].at, 10.0);
  EXPECT_EQ(s.knees[0].label, "payload 1.5 kg (Table 1)");
  EXPECT_FALSE(s.knees[1].at);  // flat
  // Interpolation: series 1 with factor 1.75: limit 1.75 between 5 (1.5) and 10 (2.0) km/h.
  j["knee"]["factor"] = 1.75;
  const auto c2 = load_json(j);
  const auto s2 = sc::summarize_campaign(c2, rs);
  EXPECT_DOUBLE_EQ(*s2.knees[0].at, 7.5);
  // A failed level before the knee: the knee is at that level.
  auto rs3 = rs;
  rs3[1] = sc::point_result_failed(points[1], "killed");
  EXPECT_DOUBLE_EQ(*sc::summarize_campaign(c, rs3).knees[0].at, 5.0);
  // The outputs depend on the results only (the same twice), and list the failed point.
  const auto md = sc::campaign_markdown(c, rs, s);
  EXPECT_EQ(md, sc::campaign_markdown(c, rs, sc::summarize_campaign(c, rs)));
  EXPECT_NE(md.find("p0012 (index 12): the run was aborted; payload_kg payload 1.5 kg (Table 1) wind_km_h 60"), std::string::npos) << md;
  EXPECT_NE(md.find("knee at 10.0 km/h"), std::string::npos) << md;
  const auto js = sc::campaign_json(c, rs, s);
  EXPECT_EQ(js["points"].size(), 26u);
  EXPECT_EQ(js["points"][3]["parameters"]["wind_km_h"], 15);
  EXPECT_EQ(js["points"][3]["final_digest"], "00000000000000ab");
}

TEST(Campaign, CellStatistics) {
  // Two grid cells x 5 samples of a uniform parameter.
  nlohmann::json j = tandem::config::read_json_file(kGusts);
  j["parameters"].push_back({{"path", "payload.mass_kg"}, {"name", "mass"}, {"values", {1.5, 3.0}}});
  j["samples"] = 5;
  j["quantiles"] = {0.0, 0.5, 1.0};
  const auto c = load_json(j);
  EXPECT_EQ(c.point_count(), 10u);
  std::vector<sc::PointResult> rs;
  for (const auto& p : sc::campaign_points(c)) {
    EXPECT_EQ(p.cell, p.index / 5);
    EXPECT_EQ(p.values[4].get<double>(), p.cell == 0 ? 1.5 : 3.0);
    sc::PointResult r;
    r.point = p;
    r.completed = true;
    r.measures.assign(c.measures.size(), std::nullopt);
    r.measures[0] = static_cast<double>(p.sample);  // d_in_band 0..4
    rs.push_back(r);
  }
  const auto s = sc::summarize_campaign(c, rs);
  ASSERT_EQ(s.cells.size(), 2u);
  const auto& st = s.cells[1].measures[0];
  EXPECT_EQ(st.n, 5u);
  EXPECT_DOUBLE_EQ(st.mean, 2.0);
  EXPECT_DOUBLE_EQ(st.sd, std::sqrt(2.5));
  EXPECT_EQ(st.quantiles, (std::vector<double>{0.0, 2.0, 4.0}));
  EXPECT_EQ(s.cells[1].measures[1].n, 0u);
  EXPECT_DOUBLE_EQ(sc::quantile_sorted({1, 2, 3, 4}, 0.25), 1.75);
  const auto md = sc::campaign_markdown(c, rs, s);
  EXPECT_NE(md.find("| 3 | 5 | 0 (0.0 %) |"), std::string::npos) << md;  // cells named by their grid values
  // One cell (the gust campaign: no grid): one row per measure.
  sc::CampaignOverrides five;
  five.samples = 5;
  const auto g = sc::load_campaign(kGusts, five);
  std::vector<sc::PointResult> one;
  for (const auto& p : sc::campaign_points(g)) {
    sc::PointResult r;
    r.point = p;
    r.completed = true;
    r.measures.assign(g.measures.size(), std::nullopt);
    r.measures[0] = static_cast<double>(p.sample);
    one.push_back(r);
  }
  const auto md1 = sc::campaign_markdown(g, one, sc::summarize_campaign(g, one));
  EXPECT_NE(md1.find("| d_in_band | 5 | 2.000 | 1.581 | 0.000 | 0.200 | 2.000 | 3.800 | 4.000 |"), std::string::npos) << md1;
}
