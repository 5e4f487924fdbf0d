// Parameter loading and validation (helicopter-model.md Section 4). Ranges are physical
// plausibility bounds for a small helicopter, wide enough for parameter studies.
#include "tandem/helicopter/params.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "number_sections.hpp"
#include "tandem/common/json_reader.hpp"

namespace tandem::helicopter {

using config::JsonReader;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Params::sigma() const { return 2.0 * c_mr_m / (kPi * R_mr_m); }
double Params::sigma_tr() const { return 2.0 * c_tr_m / (kPi * R_tr_m); }
double Params::A_tr_m2() const { return kPi * R_tr_m * R_tr_m; }
double Params::f_t() const { return 1.0 - 3.0 * S_vf_m2 / (4.0 * kPi * R_tr_m * R_tr_m); }
double Params::g_i() const { return (l_tr_m - R_mr_m - R_tr_m) / h_tr_m; }
double Params::g_f() const { return (l_tr_m - R_mr_m + R_tr_m) / h_tr_m; }

nlohmann::json read_json_file(const std::string& path) {
  return config::rethrow_as<ParamError>([&] { return config::read_json_file(path); });
}

std::string default_params_path() { return std::string(TANDEM_HELICOPTER_PARAMS_DIR) + "/xcell60.json"; }

Params load_params(const std::string& path) { return params_from_json(read_json_file(path), path); }

namespace {

/// An array of at least 2 numbers, each in [lo, hi].
std::vector<double> read_list(JsonReader& table, const std::string& key, double lo, double hi) {
  JsonReader a = table.child(key);
  if (a.array_size() < 2) a.fail("expected an array of at least 2 numbers, got " + JsonReader::describe(a.json()));
  std::vector<double> out;
  for (std::size_t i = 0; i < a.array_size(); ++i) out.push_back(a.element(i).as_number_in(lo, hi));
  return out;
}

using detail::read_numbers;

void read_tail_rotor(JsonReader& root, Params& p) {
  JsonReader s = root.child("tail_rotor");
  p.R_tr_m = s.number_in("R_tr_m", 0.01, 2);
  p.c_tr_m = s.number_in("c_tr_m", 0.001, 0.5);
  p.a_tr_1_rad = s.number_in("a_tr_1_rad", 0.5, 7.0);
  p.C_D0_tr = s.number_in("C_D0_tr", 0, 0.2);
  p.C_T_max_tr = s.number_in("C_T_max_tr", 1e-4, 0.2);
  p.n_tr = s.number_in("n_tr", 0.1, 20);
  p.d_r_trim_rad = s.number_in("d_r_trim_rad", -0.5, 0.5);
  p.l_tr_m = s.number_in("l_tr_m", 0.05, 10);
  p.h_tr_m = s.number_in("h_tr_m", 1e-3, 2);
  JsonReader t = s.child("derivative_table");
  p.tail_table.U_eq_m_s = read_list(t, "U_eq_m_s", 0, 200);
  p.tail_table.Y_dr_m_s2_rad = read_list(t, "Y_dr_m_s2_rad", -100, 0);
  p.tail_table.Y_v_1_s = read_list(t, "Y_v_1_s", -10, 0);
  p.tail_table.reference_density_kg_m3 = t.number_in("reference_density_kg_m3", 0.5, 1.5);
  const std::size_t n = p.tail_table.U_eq_m_s.size();
  if (p.tail_table.Y_dr_m_s2_rad.size() != n) t.fail_key("Y_dr_m_s2_rad", "must have as many entries as U_eq_m_s");
  if (p.tail_table.Y_v_1_s.size() != n) t.fail_key("Y_v_1_s", "must have as many entries as U_eq_m_s");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(p.tail_table.U_eq_m_s[i] > p.tail_table.U_eq_m_s[i - 1]))
      t.fail_key("U_eq_m_s[" + std::to_string(i) + "]", "must be strictly increasing");
  }
  t.done();
  s.done();
}

/// The engine's bounds depend on its own and the main rotor's values: idle below maximum power,
/// minimum rotor speed below nominal (main_rotor is read first).
void read_engine(JsonReader& root, Params& p) {
  JsonReader s = root.child("engine");
  p.P_max_W = s.number_in("P_max_W", 1, 1e6);
  p.P_idle_W = s.number_in("P_idle_W", 0, p.P_max_W);
  p.I_rot_kg_m2 = s.number_in("I_rot_kg_m2", 1e-4, 100);
  p.Omega_min_rad_s = s.number_in("Omega_min_rad_s", 0.1, p.Omega_nom_rad_s);
  s.done();
}

void read_inflow_solver(JsonReader& root, Params& p) {
  JsonReader s = root.child("inflow_solver");
  p.lambda0_first_call = s.number_in("lambda0_first_call", -1, 1);
  p.relaxation_f_j = s.number_in("relaxation_f_j", 0.05, 1.0);
  p.inflow_tolerance = s.number_in("tolerance", 1e-15, 1e-3);
  p.inflow_max_iterations = static_cast<int>(s.integer_in("max_iterations", 1, 1000));
  p.bisection_halvings = static_cast<int>(s.integer_in("bisection_halvings", 10, 200));
  p.eps_lambda = s.number_in("eps_lambda", 1e-6, 0.1);
  s.done();
}

void read_corrections(JsonReader& root, Params& p) {
  JsonReader s = root.child("corrections");
  p.corrections.c1_flap_away_from_side_wind = s.boolean("C1_flap_away_from_side_wind");
  p.corrections.c2_stabilizer_lift_minus_sign = s.boolean("C2_stabilizer_lift_minus_sign");
  p.corrections.c3_fuselage_downwash_minus_sign = s.boolean("C3_fuselage_downwash_minus_sign");
  p.corrections.c4_rotor_speed_minus_r_dot = s.boolean("C4_rotor_speed_minus_r_dot");
  p.corrections.c5_tail_mu_square_root = s.boolean("C5_tail_mu_square_root");
  s.done();
}

void read_ground_contact(JsonReader& root, Params& p) {
  JsonReader s = root.child("ground_contact");
  GroundContactParams& g = p.ground;
  g.enabled = s.boolean("enabled");
  g.ground_height_world_m = s.number_in("ground_height_world_m", -1e4, 1e4);
  JsonReader pts = s.child("contact_points_body_flu_m");
  if (pts.array_size() != kNumSkidContacts) pts.fail("expected an array of 4 points [x, y, z]");
  for (int i = 0; i < kNumSkidContacts; ++i) {
    const JsonReader pt = pts.element(i);
    if (pt.array_size() != 3) pt.fail("expected [x, y, z] in metres");
    for (int c = 0; c < 3; ++c) g.contact_points_body_flu_m[i][c] = pt.element(c).as_number_in(-5, 5);
    if (!(g.contact_points_body_flu_m[i].z() < 0)) pt.element(2).fail("must be below the CG (negative z in FLU)");
  }
  g.k_normal_N_m = s.number_in("k_normal_N_m", 10, 1e6);
  g.c_normal_N_s_m = s.number_in("c_normal_N_s_m", 0, 1e5);
  g.k_tangential_N_m = s.number_in("k_tangential_N_m", 10, 1e6);
  g.c_tangential_N_s_m = s.number_in("c_tangential_N_s_m", 0, 1e5);
  g.friction_coefficient = s.number_in("friction_coefficient", 0, 3);
  s.done();
}

/// The sections in the file's order (an error names the first bad key in that order).
Params read_params(JsonReader& root) {
  Params p;
  root.one_of("schema", {"tandem.helicopter.params.v1"});
  read_numbers(root, "mass_properties",
               {{"m_kg", &p.m_kg, 0.1, 1000},
                {"Ixx_kg_m2", &p.Ixx_kg_m2, 1e-4, 1000},
                {"Iyy_kg_m2", &p.Iyy_kg_m2, 1e-4, 1000},
                {"Izz_kg_m2", &p.Izz_kg_m2, 1e-4, 1000}});
  read_numbers(root, "main_rotor",
               {{"Omega_nom_rad_s", &p.Omega_nom_rad_s, 10, 1000},
                {"R_mr_m", &p.R_mr_m, 0.05, 10},
                {"c_mr_m", &p.c_mr_m, 0.001, 1},
                {"a_mr_1_rad", &p.a_mr_1_rad, 0.5, 7.0},
                {"C_D0", &p.C_D0, 0, 0.2},
                {"C_T_max", &p.C_T_max, 1e-4, 0.05},
                {"I_beta_mr_kg_m2", &p.I_beta_mr_kg_m2, 1e-5, 100},
                {"K_beta_N_m_rad", &p.K_beta_N_m_rad, 0, 1e4},
                {"gamma_fb", &p.gamma_fb, 0.01, 20},
                {"A_nom_rad_rad", &p.A_nom_rad_rad, 0, 20},
                {"B_nom_rad_rad", &p.B_nom_rad_rad, 0, 20},
                {"K_mu", &p.K_mu, 0, 5},
                {"eta_w", &p.eta_w, 0.5, 1.5},
                {"h_mr_m", &p.h_mr_m, 0, 2}});
  read_tail_rotor(root, p);
  read_numbers(root, "vertical_fin",
               {{"S_vf_m2", &p.S_vf_m2, 0, 1}, {"C_La_vf_1_rad", &p.C_La_vf_1_rad, 0, 7}, {"eps_vf_tr", &p.eps_vf_tr, 0, 1}});
  read_numbers(root, "horizontal_stabilizer",
               {{"S_ht_m2", &p.S_ht_m2, 0, 1}, {"C_La_ht_1_rad", &p.C_La_ht_1_rad, 0, 7}, {"l_ht_m", &p.l_ht_m, 0, 10}});
  read_numbers(root, "fuselage",
               {{"S_x_fus_m2", &p.S_x_fus_m2, 0, 10}, {"S_y_fus_m2", &p.S_y_fus_m2, 0, 10}, {"S_z_fus_m2", &p.S_z_fus_m2, 0, 10}});
  read_engine(root, p);
  read_numbers(root, "actuators",
               {{"d_col_max_rad", &p.d_col_max_rad, 0.01, 0.5},
                {"d_lat_max_rad", &p.d_lat_max_rad, 0.01, 0.5},
                {"d_lon_max_rad", &p.d_lon_max_rad, 0.01, 0.5},
                {"d_r_cmd_max_rad", &p.d_r_cmd_max_rad, 0.01, 1.0},
                {"swash_w_z_rad_s", &p.swash_w_z_rad_s, 1, 1e4},
                {"swash_w_p_rad_s", &p.swash_w_p_rad_s, 1, 1e4},
                {"swash_w_n_rad_s", &p.swash_w_n_rad_s, 1, 1e4},
                {"swash_zeta", &p.swash_zeta, 0.05, 5},
                {"tail_w_n_rad_s", &p.tail_w_n_rad_s, 1, 1e4},
                {"tail_zeta", &p.tail_zeta, 0.05, 5}});
  read_inflow_solver(root, p);
  read_numbers(root, "load_joint", {{"l_joint_m", &p.l_joint_m, 0, 5}});
  read_corrections(root, p);
  read_ground_contact(root, p);
  root.done();
  return p;
}

}  // namespace

Params params_from_json(const nlohmann::json& j, const std::string& source) {
  return config::rethrow_as<ParamError>([&] {
    JsonReader root(j, source);
    return read_params(root);
  });
}

}  // namespace tandem::helicopter
