// Parameters of the X-Cell .60 model (helicopter-model.md Section 4), its numerics, the
// correction switches C1-C5 (Section 9) and the project's skid ground-contact model.
//
// Consumes: a JSON document (params/xcell60.json), units in every key name.
// Produces: a validated Params. An unknown key, a missing key or a value out of its physical
// range throws ParamError naming the key and the file.
#pragma once
#include <Eigen/Core>
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::helicopter {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kNumSkidContacts = 4;

/// Section 9: each correction is a switch, on by default. Off reproduces the printed [G15] form.
struct Corrections {
  bool c1_flap_away_from_side_wind = true;      // b1_dot: -D_mu v_a (printed: +)
  bool c2_stabilizer_lift_minus_sign = true;    // Z_ht = -0.5 rho S (...) (printed: +)
  bool c3_fuselage_downwash_minus_sign = true;  // w_f = w_a - V_imr (printed: +)
  bool c4_rotor_speed_minus_r_dot = true;       // Omega_dot = -r_dot + ... (printed: +)
  bool c5_tail_mu_square_root = true;           // mu_tr = sqrt(u^2 + w^2)/V (printed: no sqrt)
};

/// Tail-rotor side-force derivatives, Section 4.5 (Option A), sea-level reference density.
struct TailDerivativeTable {
  std::vector<double> U_eq_m_s;
  std::vector<double> Y_dr_m_s2_rad;
  std::vector<double> Y_v_1_s;
  double reference_density_kg_m3 = 1.225;
};

/// The project's landing gear (not in [G15], Q9): four skid contact points with a unilateral
/// normal spring-damper and a tangential bristle (elastic-plastic) friction. See README.md.
struct GroundContactParams {
  bool enabled = true;
  double ground_height_world_m = 0.0;
  std::array<Eigen::Vector3d, kNumSkidContacts> contact_points_body_flu_m{};
  double k_normal_N_m = 0;        // per contact point
  double c_normal_N_s_m = 0;      // per contact point, only while in contact, force never pulls
  double k_tangential_N_m = 0;    // bristle stiffness per contact point
  double c_tangential_N_s_m = 0;  // bristle damping per contact point
  double friction_coefficient = 0;  // Coulomb limit |F_t| <= mu N
};

struct Params {
  // Section 4.1 mass properties
  double m_kg = 0, Ixx_kg_m2 = 0, Iyy_kg_m2 = 0, Izz_kg_m2 = 0;
  // main rotor
  double Omega_nom_rad_s = 0, R_mr_m = 0, c_mr_m = 0, a_mr_1_rad = 0, C_D0 = 0, C_T_max = 0;
  double I_beta_mr_kg_m2 = 0, K_beta_N_m_rad = 0, gamma_fb = 0, A_nom_rad_rad = 0, B_nom_rad_rad = 0;
  double K_mu = 0, eta_w = 0, h_mr_m = 0;
  // tail rotor
  double R_tr_m = 0, c_tr_m = 0, a_tr_1_rad = 0, C_D0_tr = 0, C_T_max_tr = 0, n_tr = 0;
  double d_r_trim_rad = 0, l_tr_m = 0, h_tr_m = 0;
  TailDerivativeTable tail_table;
  // fin, stabilizer, fuselage
  double S_vf_m2 = 0, C_La_vf_1_rad = 0, eps_vf_tr = 0;
  double S_ht_m2 = 0, C_La_ht_1_rad = 0, l_ht_m = 0;
  double S_x_fus_m2 = 0, S_y_fus_m2 = 0, S_z_fus_m2 = 0;
  // engine and rotor speed
  double P_idle_W = 0, P_max_W = 0, I_rot_kg_m2 = 0, Omega_min_rad_s = 0;
  // actuators (Section 4.2)
  double d_col_max_rad = 0, d_lat_max_rad = 0, d_lon_max_rad = 0, d_r_cmd_max_rad = 0;
  double swash_w_z_rad_s = 0, swash_w_p_rad_s = 0, swash_w_n_rad_s = 0, swash_zeta = 0;
  double tail_w_n_rad_s = 0, tail_zeta = 0;
  // inflow solver (Section 3.2)
  double lambda0_first_call = 0.035, relaxation_f_j = 0.6, inflow_tolerance = 1e-9;
  int inflow_max_iterations = 50, bisection_halvings = 60;
  double eps_lambda = 0.002;
  // load joint, FRD body [0, 0, +l_joint] (Section 6.1)
  double l_joint_m = 0.2;
  Corrections corrections;
  GroundContactParams ground;

  // Derived constants (Section 4.4)
  double sigma() const;      // main-rotor solidity 2 c / (pi R)
  double sigma_tr() const;   // tail-rotor solidity
  double A_tr_m2() const;    // pi R_tr^2
  double f_t() const;        // fin blockage 1 - 3 S_vf / (4 pi R_tr^2) (C6: as printed)
  double g_i() const;        // wake geometry (Section 3.7, Q8: divided by h_tr)
  double g_f() const;
};

/// Parse and validate. `source_name` is used in every error message (usually the file path).
Params params_from_json(const nlohmann::json& j, const std::string& source_name);
/// Read a file and parse it; errors name the file.
Params load_params(const std::string& path);
/// Path of the shipped default file params/xcell60.json.
std::string default_params_path();

/// Read a JSON file (error naming the file if it cannot be opened or parsed).
nlohmann::json read_json_file(const std::string& path);

}  // namespace tandem::helicopter
