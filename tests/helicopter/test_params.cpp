// Parameter file: Table 15.1 values, Section 4.4 derived constants (T1), and strict validation
// (unknown, missing, out-of-range keys name the key and the file).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "heli_test_util.hpp"

using namespace heli_test;

namespace {
nlohmann::json default_json() { return read_json_file(default_params_path()); }

std::string error_of(const nlohmann::json& j, const std::string& source = "test.json") {
  try {
    params_from_json(j, source);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}
std::string gains_error_of(const nlohmann::json& j) {
  try {
    adaptation_gains_from_json(j, "gains.json");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(HeliParams, Table151Values) {
  const Params& p = params();
  EXPECT_EQ(p.m_kg, 8.2);
  EXPECT_EQ(p.Ixx_kg_m2, 0.18);
  EXPECT_EQ(p.Iyy_kg_m2, 0.34);
  EXPECT_EQ(p.Izz_kg_m2, 0.28);
  EXPECT_EQ(p.K_beta_N_m_rad, 54);
  EXPECT_EQ(p.Omega_nom_rad_s, 167);
  EXPECT_EQ(p.R_mr_m, 0.775);
  EXPECT_EQ(p.c_mr_m, 0.058);
  EXPECT_EQ(p.C_T_max, 0.0055);
  EXPECT_EQ(p.n_tr, 4.66);
  EXPECT_EQ(p.d_r_trim_rad, 0.1);
  EXPECT_EQ(p.S_z_fus_m2, 0.15);
  EXPECT_EQ(p.l_tr_m, 0.91);
  EXPECT_EQ(p.h_tr_m, 0.08);
  EXPECT_EQ(p.l_ht_m, 0.71);
  EXPECT_EQ(p.P_max_W, 2000);
  EXPECT_EQ(p.l_joint_m, 0.2);
  EXPECT_TRUE(p.corrections.c1_flap_away_from_side_wind && p.corrections.c2_stabilizer_lift_minus_sign &&
              p.corrections.c3_fuselage_downwash_minus_sign && p.corrections.c4_rotor_speed_minus_r_dot &&
              p.corrections.c5_tail_mu_square_root);
  ASSERT_EQ(p.tail_table.U_eq_m_s.size(), 11u);
  EXPECT_EQ(p.tail_table.Y_dr_m_s2_rad[0], -5.15);
  EXPECT_EQ(p.tail_table.Y_v_1_s[10], -0.0856);
}

// T1: Section 4.4 derived constants to 4 significant digits.
TEST(HeliParams, T1DerivedConstants) {
  const Params& p = params();
  const double rho = 1.225;
  const double V_tip = p.Omega_nom_rad_s * p.R_mr_m;
  const double Omega_tr = p.n_tr * p.Omega_nom_rad_s;
  const double V_tip_tr = Omega_tr * p.R_tr_m;
  const double lock = rho * p.c_mr_m * p.a_mr_1_rad * std::pow(p.R_mr_m, 4) / p.I_beta_mr_kg_m2;
  const double rel = 5e-4;
  EXPECT_TRUE(near_rel(p.sigma(), 0.047646, rel, 0));
  EXPECT_TRUE(near_rel(p.sigma_tr(), 0.14202, rel, 0));
  EXPECT_TRUE(near_rel(lock, 3.71, 2e-3, 0));  // printed to 3 digits
  EXPECT_TRUE(near_rel(16.0 / (p.gamma_fb * p.Omega_nom_rad_s), 0.11976, rel, 0));
  EXPECT_TRUE(near_rel(V_tip, 129.43, rel, 0));
  EXPECT_TRUE(near_rel(rho * V_tip * V_tip * kPi * p.R_mr_m * p.R_mr_m, 38719, rel, 0));
  EXPECT_TRUE(near_rel(Omega_tr, 778.2, rel, 0));
  EXPECT_TRUE(near_rel(V_tip_tr, 101.17, rel, 0));
  EXPECT_TRUE(near_rel(p.A_tr_m2(), 0.053093, rel, 0));
  EXPECT_TRUE(near_rel(p.f_t(), 0.83049, rel, 0));
  EXPECT_TRUE(near_rel(p.f_t() * p.C_T_max_tr * rho * V_tip_tr * V_tip_tr * p.A_tr_m2(), 27.6, 2e-3, 0));
  EXPECT_TRUE(near_rel(p.g_i(), 0.0625, rel, 0));
  EXPECT_TRUE(near_rel(p.g_f(), 3.3125, rel, 0));
  EXPECT_TRUE(near_rel(p.I_rot_kg_m2, 2.5 * p.I_beta_mr_kg_m2, 1e-12, 0));
  // Hover yaw control power N_dr = -m Y_dr l_tr / Izz = 137 rad/s^2 per rad (Section 4.5).
  EXPECT_TRUE(near_rel(-p.m_kg * p.tail_table.Y_dr_m_s2_rad[0] * p.l_tr_m / p.Izz_kg_m2, 137, 5e-3, 0));
}

TEST(HeliParams, UnknownKeyIsAnErrorNamingKeyAndFile) {
  nlohmann::json j = default_json();
  j["main_rotor"]["R_mr_inch"] = 30.5;
  const std::string e = error_of(j, "my_heli.json");
  EXPECT_NE(e.find("my_heli.json: $.main_rotor.R_mr_inch: unknown key"), std::string::npos) << e;
  nlohmann::json j2 = default_json();
  j2["extra_section"] = nlohmann::json::object();
  EXPECT_NE(error_of(j2).find("$.extra_section: unknown key"), std::string::npos) << error_of(j2);
}

TEST(HeliParams, MissingKeyIsAnError) {
  nlohmann::json j = default_json();
  j["engine"].erase("P_max_W");
  const std::string e = error_of(j);
  EXPECT_NE(e.find("test.json: $.engine.P_max_W: missing"), std::string::npos) << e;
  nlohmann::json j2 = default_json();
  j2.erase("ground_contact");
  EXPECT_NE(error_of(j2).find("$.ground_contact: missing"), std::string::npos) << error_of(j2);
}

TEST(HeliParams, OutOfRangeAndWrongTypeAreErrors) {
  struct Case {
    const char* section;
    const char* key;
    nlohmann::json value;
  };
  const Case cases[] = {{"mass_properties", "m_kg", -8.2},      {"main_rotor", "R_mr_m", 0.0},
                        {"main_rotor", "eta_w", 3.0},           {"actuators", "swash_zeta", 0.0},
                        {"ground_contact", "friction_coefficient", -0.1}, {"engine", "Omega_min_rad_s", 500.0},
                        {"mass_properties", "Izz_kg_m2", "0.28"}, {"corrections", "C2_stabilizer_lift_minus_sign", 1}};
  for (const Case& c : cases) {
    nlohmann::json j = default_json();
    j[c.section][c.key] = c.value;
    const std::string e = error_of(j, "bad.json");
    EXPECT_NE(e.find("bad.json: $." + std::string(c.section) + "." + c.key + ": "), std::string::npos)
        << c.key << ": " << e;
  }
  nlohmann::json j = default_json();
  j["tail_rotor"]["derivative_table"]["Y_v_1_s"][3] = 0.05;  // sign: the derivatives are negative
  EXPECT_NE(error_of(j).find("$.tail_rotor.derivative_table.Y_v_1_s[3]: value 0.05 is outside [-10.0, 0.0]"),
            std::string::npos)
      << error_of(j);
  nlohmann::json j2 = default_json();
  j2["tail_rotor"]["derivative_table"]["Y_v_1_s"].erase(0);
  EXPECT_NE(error_of(j2).find("$.tail_rotor.derivative_table.Y_v_1_s: must have as many entries as U_eq_m_s"),
            std::string::npos)
      << error_of(j2);
  nlohmann::json j3 = default_json();
  j3["ground_contact"]["contact_points_body_flu_m"][2][2] = 0.1;  // above the CG
  EXPECT_NE(error_of(j3).find("$.ground_contact.contact_points_body_flu_m[2][2]: must be below the CG"),
            std::string::npos)
      << error_of(j3);
}

TEST(HeliParams, FileErrorsNameTheFile) {
  try {
    load_params("/nonexistent/heli.json");
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/heli.json: cannot open file"), std::string::npos) << e.what();
  }
  const std::string path = ::testing::TempDir() + "broken_heli.json";
  std::ofstream(path) << "{ \"schema\": ";
  try {
    load_params(path);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": invalid JSON"), std::string::npos) << e.what();
  }
}

TEST(HeliParams, AdaptationGainsFileAndValidation) {
  const AdaptationGains& g = gains();
  EXPECT_EQ(g.Kv_1_s, 0.9);  // README "Flight fidelity": 0.9 / 0.05 with the disturbance observer (spec 8.4: 0.7 / 0.1)
  EXPECT_EQ(g.Kvi_1_s2, 0.05);
  EXPECT_EQ(g.Kphi_1_s, 16);
  EXPECT_EQ(g.Kpq, 0.006);
  EXPECT_EQ(g.Kir, 0.25);
  EXPECT_EQ(g.k_ct_1_rad, 3.7);
  EXPECT_NEAR(g.att_max_rad, 25 * kDeg, 1e-15);
  EXPECT_TRUE(g.authority_bound);  // docs/strong-wind.md
  EXPECT_EQ(g.thrust_reserve, 0.15);
  EXPECT_TRUE(g.load_ff_enabled);
  EXPECT_EQ(g.load_ff_gain, 1.0);
  EXPECT_EQ(g.load_ff_filter_time_constant_s, 0.2);
  EXPECT_TRUE(g.load_ff_tilt_uses_load);
  EXPECT_TRUE(g.load_ff_flap_correction);
  EXPECT_TRUE(g.dob_enabled);
  EXPECT_EQ(g.dob_filter_time_constant_s, 0.3);
  EXPECT_EQ(g.dob_model_time_constant_s, 0.15);
  EXPECT_EQ(g.dob_a_max_m_s2, 2.0);
  EXPECT_TRUE(g.cmd_ff_enabled);
  EXPECT_EQ(g.cmd_ff_filter_time_constant_s, 0.1);
  EXPECT_EQ(g.cmd_ff_a_max_m_s2, 0.5);
  const nlohmann::json base = read_json_file(default_adaptation_gains_path());
  nlohmann::json j = base;
  j["rate"]["Kpp"] = 0.005;
  EXPECT_NE(gains_error_of(j).find("$.rate.Kpp: unknown key"), std::string::npos) << gains_error_of(j);
  j = base;
  j["governor"].erase("Kgi_1_rad");
  EXPECT_NE(gains_error_of(j).find("$.governor.Kgi_1_rad: missing"), std::string::npos) << gains_error_of(j);
  for (const char* key : {"authority_bound", "thrust_reserve"}) {
    j = base;
    j["velocity"].erase(key);
    EXPECT_NE(gains_error_of(j).find("gains.json: $.velocity." + std::string(key) + ": missing"), std::string::npos)
        << gains_error_of(j);
  }
  j = base;
  j["velocity"]["att_max_deg"] = 90;
  EXPECT_NE(gains_error_of(j).find("gains.json: $.velocity.att_max_deg: value 90.0 is outside [1.0, 60.0]"), std::string::npos)
      << gains_error_of(j);
  // load_feedforward block (project addition): every key required, typed and in range
  j = base;
  j.erase("load_feedforward");
  EXPECT_NE(gains_error_of(j).find("gains.json: $.load_feedforward: missing"), std::string::npos) << gains_error_of(j);
  for (const char* key : {"enabled", "gain", "filter_time_constant_s", "tilt_uses_load", "flap_correction"}) {
    j = base;
    j["load_feedforward"].erase(key);
    EXPECT_NE(gains_error_of(j).find("gains.json: $.load_feedforward." + std::string(key) + ": missing"), std::string::npos)
        << gains_error_of(j);
  }
  // disturbance_observer and command_feedforward blocks (README "Flight fidelity"): the same strictness
  for (const auto& [block, keys] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"disturbance_observer", {"enabled", "filter_time_constant_s", "model_time_constant_s", "a_max_m_s2"}},
           {"command_feedforward", {"enabled", "filter_time_constant_s", "a_max_m_s2"}}}) {
    j = base;
    j.erase(block);
    EXPECT_NE(gains_error_of(j).find("gains.json: $." + block + ": missing"), std::string::npos) << gains_error_of(j);
    for (const auto& key : keys) {
      j = base;
      j[block].erase(key);
      EXPECT_NE(gains_error_of(j).find("gains.json: $." + block + "." + key + ": missing"), std::string::npos)
          << gains_error_of(j);
    }
  }
  j = base;
  j["disturbance_observer"]["filter_time_constant_s"] = 0.0;  // the filtered derivative divides by it
  EXPECT_NE(gains_error_of(j).find("$.disturbance_observer.filter_time_constant_s: value 0.0 is outside"), std::string::npos)
      << gains_error_of(j);
  j = base;
  j["load_feedforward"]["tau_s"] = 0.2;
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward.tau_s: unknown key"), std::string::npos) << gains_error_of(j);
  j = base;
  j["load_feedforward"]["enabled"] = 1;
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward.enabled: expected true or false"), std::string::npos) << gains_error_of(j);
  j = base;
  j["load_feedforward"]["gain"] = 1.5;
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward.gain: value 1.5 is outside [0.0, 1.0]"), std::string::npos)
      << gains_error_of(j);
  j = base;
  j["load_feedforward"]["gain"] = "1";
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward.gain: expected a number"), std::string::npos) << gains_error_of(j);
  j = base;
  j["load_feedforward"]["filter_time_constant_s"] = -0.1;
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward.filter_time_constant_s: value -0.1 is outside [0.0, 10.0]"), std::string::npos)
      << gains_error_of(j);
  j = base;
  j["load_feedforward"] = true;
  EXPECT_NE(gains_error_of(j).find("$.load_feedforward: expected an object"), std::string::npos) << gains_error_of(j);
  j = base;
  j["load_feedforward"] = {{"enabled", false},        {"gain", 0.0},           {"filter_time_constant_s", 0.0},
                           {"tilt_uses_load", false}, {"flap_correction", false}};  // the range ends are valid
  EXPECT_EQ(gains_error_of(j), "");
}
