// The parameter loader: every key required, bad keys named with their source, the payload's
// scaled constants derived from the mass and area ratios.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

nlohmann::json table1_json() {
  std::ifstream in(table1_path());
  return nlohmann::json::parse(in);
}

// Expects load_cable_params to throw invalid_argument whose message names the source, `key` and
// `what` is wrong with it.
void expect_rejected(const nlohmann::json& j, const std::string& key, const std::string& what) {
  try {
    load_cable_params(j, "unit-test-source.json");
    FAIL() << "accepted a bad '" << key << "'";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unit-test-source.json: $." + key + ": " + what), std::string::npos) << msg;
  }
}

TEST(CableParams, Table1FileLoadsAndRoundTrips) {
  const CableParams p = table1();
  EXPECT_EQ(p.masses_per_cable, 39);
  EXPECT_EQ(p.link_mass_kg, 0.0064);
  EXPECT_EQ(p.spring_rate_n_m, 10000.0);
  EXPECT_EQ(p.gravity_m_s2, 9.7917);
  EXPECT_EQ(p.air_density_kg_m3, 1.151);
  const CableParams q = load_cable_params(to_json(p), "round-trip");
  EXPECT_EQ(to_json(q), to_json(p));
}

TEST(CableParams, PayloadConstantsAreDerivedFromMassAndAreaRatios) {
  CableParams p = table1();
  p.payload_mass_kg = 2.0;          // change the inputs: the derived values must follow
  p.payload_edge_length_m = 0.3;
  const DerivedConstants d = derive(p);
  const double mass_ratio = 2.0 / p.link_mass_kg;
  const double area_ratio = (0.3 * 0.3) / (p.cable_diameter_m * p.spring_rest_length_m);
  EXPECT_DOUBLE_EQ(d.mass_ratio, mass_ratio);
  EXPECT_DOUBLE_EQ(d.area_ratio, area_ratio);
  EXPECT_DOUBLE_EQ(d.payload_ground_repulsion_n_m, p.ground_repulsion_n_m * mass_ratio);
  EXPECT_DOUBLE_EQ(d.payload_ground_friction_n_s_m, p.ground_friction_n_s_m * mass_ratio);
  EXPECT_DOUBLE_EQ(d.payload_ground_absorption_n_s_m, p.ground_absorption_n_s_m * mass_ratio);
  EXPECT_DOUBLE_EQ(d.payload_air_friction_n_s_m, p.air_friction_n_s_m * area_ratio);
  EXPECT_DOUBLE_EQ(d.link_drag_factor_kg_m, 0.5 * p.air_density_kg_m3 * p.cable_drag_coefficient * 0.01 * 0.1);
  EXPECT_DOUBLE_EQ(d.payload_drag_factor_kg_m, 0.5 * p.air_density_kg_m3 * p.payload_drag_coefficient * 0.09);
  EXPECT_EQ(d.mass_count, 79);
  EXPECT_DOUBLE_EQ(d.cable_length_m, 4.0);
}

TEST(CableParams, UnknownMissingMistypedAndOutOfRangeKeysAreNamed) {
  const nlohmann::json good = table1_json();
  {
    nlohmann::json j = good;
    j["spring_rate_kn_m"] = 10.0;
    expect_rejected(j, "spring_rate_kn_m", "unknown key");
  }
  for (const auto& item : good.items()) {
    nlohmann::json j = good;
    j.erase(item.key());
    expect_rejected(j, item.key(), "missing");
  }
  {
    nlohmann::json j = good;
    j["link_mass_kg"] = "0.0064";
    expect_rejected(j, "link_mass_kg", "expected a number");
  }
  {
    nlohmann::json j = good;
    j["masses_per_cable"] = 39.5;
    expect_rejected(j, "masses_per_cable", "expected an integer");
  }
  {
    nlohmann::json j = good;
    j["masses_per_cable"] = 0;
    expect_rejected(j, "masses_per_cable", "value 0 is outside [1, 10000]");
  }
  {
    nlohmann::json j = good;
    j["spring_tension_only"] = 1;
    expect_rejected(j, "spring_tension_only", "expected true or false");
  }
  for (const char* key : {"link_mass_kg", "payload_mass_kg", "spring_rate_n_m", "spring_rest_length_m",
                          "cable_diameter_m", "payload_edge_length_m"}) {
    nlohmann::json j = good;
    j[key] = 0.0;
    expect_rejected(j, key, "value 0.0 is not > 0.0");
  }
  for (const char* key : {"air_friction_n_s_m", "ground_repulsion_n_m", "spring_friction_n_s_m",
                          "cable_drag_coefficient", "air_density_kg_m3"}) {
    nlohmann::json j = good;
    j[key] = -1.0;
    expect_rejected(j, key, "value -1.0 is not >= 0.0");
  }
}

TEST(CableParams, DeriveChecksTheRangesOfAStruct) {
  CableParams p = table1();
  p.link_mass_kg = 0.0;
  try {
    derive(p, "hand-made");
    FAIL() << "accepted link_mass_kg = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hand-made: $.link_mass_kg: value 0.0 is not > 0.0"), std::string::npos)
        << e.what();
  }
  p = table1();
  p.masses_per_cable = 0;
  EXPECT_THROW(derive(p), std::invalid_argument);
}

TEST(CableParams, FileErrorsNameThePath) {
  try {
    load_cable_params_file("/nonexistent/cable.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cable.json: cannot open file"), std::string::npos) << e.what();
  }
  try {
    load_cable_params_file(table1_path(), "/cable");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("table1.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::cable::test
