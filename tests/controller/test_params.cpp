// ControllerParams: the Section 6 defaults, the JSON round trip, and errors naming the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "tandem/controller/controller_params.hpp"

namespace tandem::test {
namespace {

using controller::Combination;
using controller::ControllerParams;
using controller::ParamError;

std::string error_of(const nlohmann::json& j) {
  try {
    ControllerParams::from_json(j, "test.json");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, Section6Defaults) {
  // The table of controller-notes.md, Section 6.
  const ControllerParams p = ControllerParams::section6();
  EXPECT_EQ(p.k_x1, 0.75);
  EXPECT_EQ(p.k_y1, 0.75);
  EXPECT_EQ(p.k_z1, 0.75);
  EXPECT_EQ(p.k_x2, 0.475);
  EXPECT_EQ(p.k_y2, 0.475);
  EXPECT_EQ(p.k_z2, 0.475);
  EXPECT_EQ(p.k_swing_1_s, 0.0);  // the paper's task 3 has no swing-damping term
  EXPECT_EQ(p.k_gamma1_1, 0.01);
  EXPECT_EQ(p.k_gamma1_2, 0.2);
  EXPECT_EQ(p.force_window_samples, 60);
  EXPECT_EQ(p.d_min_m, 3.0);
  EXPECT_EQ(p.d_max_m, 5.0);
  EXPECT_EQ(p.k_d1, 0.5);
  EXPECT_EQ(p.k_d2, 0.75);
  EXPECT_EQ(p.k_gamma2_1, 0.5);
  EXPECT_EQ(p.k_gamma2_2, 0.75);
  EXPECT_EQ(p.k_psi1_1, 0.5);
  EXPECT_EQ(p.k_psi1_2, 0.75);
  EXPECT_EQ(p.k_psi2_1, 0.5);
  EXPECT_EQ(p.k_psi2_2, 0.75);
  EXPECT_EQ(p.potential_a_x, 2.0);
  EXPECT_EQ(p.potential_a_y, 2.0);
  EXPECT_EQ(p.potential_a_z, 2.0);
  EXPECT_EQ(p.potential_n, 2);
  EXPECT_EQ(p.varsigma, 0.001);
  EXPECT_EQ(p.k_V, 0.1);
  EXPECT_EQ(p.cable_length_m, 4.0);
  EXPECT_EQ(p.combination, Combination::kNested);
  EXPECT_TRUE(p.swing_feedforward);
  EXPECT_NO_THROW(p.validate("defaults"));
}

TEST(Params, JsonRoundTripIsExact) {
  ControllerParams p = ControllerParams::section6();
  p.k_V = 0.1 + 1e-17 * 3;  // a value whose shortest decimal form matters
  p.varsigma = 1.0 / 3.0 * 0.003;
  p.combination = Combination::kStrictAugmented;
  p.swing_feedforward = false;
  p.pinv.damping = 0.01;
  const nlohmann::json j = p.to_json();
  const ControllerParams q = ControllerParams::from_json(nlohmann::json::parse(j.dump()), "roundtrip");
  EXPECT_EQ(q.to_json(), j);
  EXPECT_EQ(q.varsigma, p.varsigma);
  EXPECT_EQ(q.combination, Combination::kStrictAugmented);
  EXPECT_FALSE(q.swing_feedforward);
  EXPECT_EQ(q.pinv.damping, 0.01);
}

TEST(Params, MissingKeyIsNamed) {
  nlohmann::json j = ControllerParams::section6().to_json();
  j["task2_distance"].erase("k_d1");
  const std::string e = error_of(j);
  EXPECT_NE(e.find("test.json: $.task2_distance.k_d1: missing"), std::string::npos) << e;
  j = ControllerParams::section6().to_json();
  j.erase("task4_orientation");
  EXPECT_NE(error_of(j).find("test.json: $.task4_orientation: missing"), std::string::npos) << error_of(j);
}

TEST(Params, UnknownKeyIsNamed) {
  nlohmann::json j = ControllerParams::section6().to_json();
  j["task2_distance"]["k_d3"] = 1.0;
  std::string e = error_of(j);
  EXPECT_NE(e.find("test.json: $.task2_distance.k_d3: unknown key"), std::string::npos) << e;
  j = ControllerParams::section6().to_json();
  j["wind"] = nlohmann::json::object();
  e = error_of(j);
  EXPECT_NE(e.find("test.json: $.wind: unknown key"), std::string::npos) << e;
}

TEST(Params, BadValuesAreNamed) {
  struct Case {
    const char* group;
    const char* key;
    nlohmann::json value;
    const char* needle;
  } cases[] = {
      {"task1_obstacles", "k_V", -0.1, "value -0.1 is not > 0.0"},
      {"task1_obstacles", "k_V", "0.1", "expected a number"},
      {"task1_obstacles", "n", 3, "expected an even integer, got 3"},
      {"task1_obstacles", "n", 2.0, "expected an integer"},
      {"task2_load_share", "force_window_samples", 0, "value 0 is outside [1, 1024]"},
      {"task2_load_share", "force_window_samples", 5000, "value 5000 is outside [1, 1024]"},
      {"numerics", "pinv_damping", -1.0, "value -1.0 is not >= 0.0"},
      {"task3_xy", "k_swing_1_s", -0.3, "value -0.3 is not >= 0.0"},
      {"task3_xy", "swing_mean_samples", 0, "value 0 is outside [1, 1048576]"},
      {"combination", "mode", "priority", "'priority' is not one of: nested, strict_augmented"},
      {"combination", "swing_feedforward", 1, "expected true or false"},
      {"task2_distance", "d_max_m", 2.0, "must be greater than task2_distance.d_min_m"},
      {"task2_distance", "d_max_m", 7.999, "must be below 2 sqrt(l^2 - h_min^2)"},
      {"geometry", "cable_length_m", 0.0, "value 0.0 is not > 0.0"},
  };
  for (const auto& c : cases) {
    nlohmann::json j = ControllerParams::section6().to_json();
    j[c.group][c.key] = c.value;
    const std::string e = error_of(j);
    EXPECT_NE(e.find("test.json: $." + std::string(c.group) + "." + c.key + ": " + c.needle), std::string::npos)
        << c.group << "." << c.key << ": " << e;
  }
  nlohmann::json j = ControllerParams::section6().to_json();
  j["task3_xy"] = 3;
  EXPECT_NE(error_of(j).find("test.json: $.task3_xy: expected an object"), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(nlohmann::json::array()).find("test.json: $: expected an object"), std::string::npos);
}

TEST(Params, ValidateChecksTheStruct) {
  ControllerParams p = ControllerParams::section6();
  p.k_V = -1.0;
  try {
    p.validate("hand-made");
    ADD_FAILURE() << "accepted k_V = -1";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("hand-made: $.task1_obstacles.k_V: value -1.0 is not > 0.0"), std::string::npos)
        << e.what();
  }
  p = ControllerParams::section6();
  p.potential_n = 3;
  EXPECT_THROW(p.validate("hand-made"), ParamError);
  p = ControllerParams::section6();
  p.d_max_m = p.d_min_m;
  EXPECT_THROW(p.validate("hand-made"), ParamError);
}

TEST(Params, FileErrorsNameTheFile) {
  const std::string dir = ::testing::TempDir();
  const std::string good = dir + "/tandem_ctrl_params_good.json";
  const std::string bad = dir + "/tandem_ctrl_params_bad.json";
  std::ofstream(good) << ControllerParams::section6().to_json().dump(2);
  std::ofstream(bad) << "{ \"geometry\": { \"cable_length_m\": 4.0, } }";
  EXPECT_EQ(ControllerParams::load_file(good).to_json(), ControllerParams::section6().to_json());
  try {
    ControllerParams::load_file(bad);
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ": invalid JSON at byte"), std::string::npos) << e.what();
  }
  try {
    ControllerParams::load_file(dir + "/does_not_exist.json");
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.json: cannot open file"), std::string::npos) << e.what();
  }
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

TEST(Params, CheckedInSection6FileMatchesTheDefaults) {
  // components/controller/core/params/section6.json is what shells and scenarios load.
  const char* src = std::getenv("TANDEM_SOURCE_DIR");  // set by tandem_add_gtest under ctest
  if (src == nullptr) src = TANDEM_SOURCE_DIR_FALLBACK;
  const ControllerParams p =
      ControllerParams::load_file(std::string(src) + "/components/controller/core/params/section6.json");
  EXPECT_EQ(p.to_json(), ControllerParams::section6().to_json());
}

}  // namespace
}  // namespace tandem::test
