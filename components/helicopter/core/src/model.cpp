// The plant, helicopter-model.md Sections 3 (equations, in the evaluation order of 3.14),
// 5 (RK4), 6 (load and wind); the skid contact is the project's (README.md).
#include "tandem/helicopter/model.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tandem/helicopter/frames.hpp"
#include "tandem/helicopter/inflow.hpp"

namespace tandem::helicopter {

namespace {
constexpr double kPi = 3.14159265358979323846;

inline double clampd(double x, double lo, double hi) { return std::fmax(lo, std::fmin(hi, x)); }
inline double sgn(double x) { return (x > 0) - (x < 0); }

/// Linear interpolation in the Section 4.5 table, end values held outside.
double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}


Eigen::Vector3d contact_point_frd(const Params& p, int i) { return flip_yz(p.ground.contact_points_body_flu_m[i]); }

/// Normal force of one skid point (unilateral spring-damper), given its NED depth below the
/// ground plane (positive = penetrating) and NED vertical velocity.
double skid_normal_force(const GroundContactParams& g, double depth_m, double vz_ned_m_s) {
  if (depth_m <= 0.0) return 0.0;
  return std::fmax(0.0, g.k_normal_N_m * depth_m + g.c_normal_N_s_m * vz_ned_m_s);
}

/// Sum of the skid normal forces and whether any point penetrates (for Outputs).
void skid_normal_total(const Params& p, const StateVector& x, double& total_N, bool& any_contact) {
  total_N = 0.0;
  any_contact = false;
  if (!p.ground.enabled) return;
  Eigen::Vector4d q = x.segment<4>(kQuat);
  q /= q.norm();
  const Eigen::Matrix3d R = rotation_from_quat(q);
  const Eigen::Vector3d v = x.segment<3>(kVb), w = x.segment<3>(kWb);
  const double ground_z_ned = -p.ground.ground_height_world_m;
  for (int i = 0; i < kNumSkidContacts; ++i) {
    const Eigen::Vector3d r = contact_point_frd(p, i);
    const Eigen::Vector3d pc = x.segment<3>(kPn) + R * r;
    const Eigen::Vector3d vc = R * (v + w.cross(r));
    const double depth = pc.z() - ground_z_ned;
    if (depth > 0.0) any_contact = true;
    total_N += skid_normal_force(p.ground, depth, vc.z());
  }
}
}  // namespace

InflowConstants inflow_constants(const Params& p) {
  InflowConstants c;
  c.a_sigma = p.a_mr_1_rad * p.sigma();
  c.eta_w = p.eta_w;
  c.C_T_max = p.C_T_max;
  c.eps_lambda = p.eps_lambda;
  c.relaxation = p.relaxation_f_j;
  c.tolerance = p.inflow_tolerance;
  c.max_iterations = p.inflow_max_iterations;
  c.bisection_halvings = p.bisection_halvings;
  return c;
}

// --------------------------------------------------------------------------------------------
void State::pack(double* out) const {
  for (int i = 0; i < kStateSize; ++i) out[i] = x[i];
  out[kStateSize] = lambda0_warm;
}

std::vector<double> State::to_vector() const {
  std::vector<double> v(kPackedSize);
  pack(v.data());
  return v;
}

State State::from_vector(const std::vector<double>& v) {
  if (v.size() != static_cast<std::size_t>(kStateSize) + 1)
    throw std::invalid_argument("State::from_vector: expected 36 numbers, got " + std::to_string(v.size()));
  State s;
  for (int i = 0; i < kStateSize; ++i) s.x[i] = v[i];
  s.lambda0_warm = v[kStateSize];
  return s;
}

ServoInputs saturate(const Params& p, const ServoInputs& in) {
  ServoInputs o;
  o.d_col_rad = clampd(in.d_col_rad, -p.d_col_max_rad, p.d_col_max_rad);
  o.d_lat_rad = clampd(in.d_lat_rad, -p.d_lat_max_rad, p.d_lat_max_rad);
  o.d_lon_rad = clampd(in.d_lon_rad, -p.d_lon_max_rad, p.d_lon_max_rad);
  o.d_r_cmd_rad = clampd(in.d_r_cmd_rad, -p.d_r_cmd_max_rad, p.d_r_cmd_max_rad);
  o.d_t = clampd(in.d_t, 0.0, 1.0);
  return o;
}

double swash_servo_output(const Params& p, double x1, double x3) {
  // y = (w_p / w_z) (x1 + (w_z - w_p) x3), DC gain 1 (Section 3.12).
  return (p.swash_w_p_rad_s / p.swash_w_z_rad_s) * (x1 + (p.swash_w_z_rad_s - p.swash_w_p_rad_s) * x3);
}

void set_servos_at_rest(const Params& p, const ServoInputs& c, StateVector& x) {
  const double cs[3] = {c.d_col_rad, c.d_lat_rad, c.d_lon_rad};
  const int base[3] = {kServoCol, kServoLat, kServoLon};
  for (int i = 0; i < 3; ++i) {
    x[base[i]] = cs[i];
    x[base[i] + 1] = 0.0;
    x[base[i] + 2] = cs[i] / p.swash_w_p_rad_s;
  }
  x[kServoTr] = c.d_r_cmd_rad;
  x[kServoTr + 1] = 0.0;
}

// --------------------------------------------------------------------------------------------
// One piece: it follows the evaluation order of helicopter-model.md Section 3.14 (Sections
// 3.1-3.13 and 6.1: air-relative velocity, main rotor and inflow, flapping, fuselage, wake and
// stabilizer, tail rotor and fin, engine, load and skids, rigid body, servos), each numbered
// step below naming its section; the later steps use many of the intermediate values before them.
StateVector state_derivative(const Params& P, const StateVector& x, double lambda_start, const ServoInputs& cmd,
                             const Environment& env, const HookInput& hook, double tau_s,
                             const Eigen::Vector3d& extra_force_world_n, ModelDiagnostics* diag) {
  const Corrections& C = P.corrections;
  const double rho = env.rho_kg_m3;
  const double m = P.m_kg;

  // 1. Normalised attitude copy, R_NB; servo outputs -> actual deflections.
  Eigen::Vector4d q = x.segment<4>(kQuat);
  q /= q.norm();
  const Eigen::Matrix3d R = rotation_from_quat(q);
  const Eigen::Vector3d vB = x.segment<3>(kVb);
  const Eigen::Vector3d wB = x.segment<3>(kWb);
  const double u = vB.x(), v = vB.y(), w = vB.z();
  const double pr = wB.x(), qr = wB.y(), rr = wB.z();
  const double a1 = x[kA1], b1 = x[kB1], Omega = x[kOmega];

  const double d_col = swash_servo_output(P, x[kServoCol], x[kServoCol + 2]);
  const double d_lat = swash_servo_output(P, x[kServoLat], x[kServoLat + 2]);
  const double d_lon = swash_servo_output(P, x[kServoLon], x[kServoLon + 2]);
  const double d_r = x[kServoTr] + P.d_r_trim_rad;  // Eq. 15.51

  // 2. Air-relative velocity (3.1): wind W -> N -> B.
  const Eigen::Vector3d wind_B = R.transpose() * flip_yz(env.wind_world_m_s);
  const double ua = u - wind_B.x(), va = v - wind_B.y(), wa = w - wind_B.z();

  // 3. Main rotor (3.2, 3.3). Ratios use the guarded rotor speed (Section 5, Guards); forces
  // scale with (Omega/Omega_min)^2 below the guard so that a stopped rotor makes no force
  // (project reading, README "open points"; identical to the spec for Omega >= Omega_min).
  const double Omega_g = std::fmax(Omega, P.Omega_min_rad_s);
  const double low_speed_scale = (Omega >= P.Omega_min_rad_s) ? 1.0 : (Omega / P.Omega_min_rad_s) * (Omega / P.Omega_min_rad_s);
  const double V_tip = Omega_g * P.R_mr_m;
  const double mu = std::sqrt(ua * ua + va * va) / V_tip;
  const double mu_z = wa / V_tip;
  const InflowSolution inflow = solve_inflow(inflow_constants(P), mu, mu_z, d_col, lambda_start);
  const double lambda0 = inflow.lambda0;
  const double C_T = inflow.C_T;
  const double rotor_area = kPi * P.R_mr_m * P.R_mr_m;
  const double T_mr = C_T * rho * V_tip * V_tip * rotor_area * low_speed_scale;
  const double V_imr = lambda0 * V_tip * std::sqrt(low_speed_scale);
  const double sigma = P.sigma();
  const double C_Q = C_T * (lambda0 - mu_z) + (P.C_D0 * sigma / 8.0) * (1.0 + 7.0 * mu * mu / 3.0);
  const double Q_mr = C_Q * rho * V_tip * V_tip * rotor_area * P.R_mr_m * low_speed_scale;

  // 4. Flapping (3.4) and main-rotor forces / moments (3.5).
  const double tau_e = 16.0 / (P.gamma_fb * Omega_g);
  const double speed_ratio = Omega / P.Omega_nom_rad_s;
  const double A_lon = P.A_nom_rad_rad * speed_ratio * speed_ratio;
  const double B_lat = P.B_nom_rad_rad * speed_ratio * speed_ratio;
  const double D_mu = 2.0 * P.K_mu * (4.0 * d_col / 3.0 - lambda0);
  const double D_z = P.K_mu * 16.0 * mu * mu /
                     ((1.0 - mu * mu / 2.0) * (8.0 * std::fabs(mu) + P.a_mr_1_rad * sigma)) * sgn(ua);
  // (the airflow forcing fades with the rotor forces below Omega_min: a stopped rotor does not flap)
  const double a1_dot = -qr - a1 / tau_e + (low_speed_scale / tau_e) * (D_mu * ua / V_tip + D_z * wa / V_tip) +
                        (A_lon / tau_e) * d_lon;
  const double c1_sign = C.c1_flap_away_from_side_wind ? -1.0 : 1.0;  // [C1]
  const double b1_dot = -pr - b1 / tau_e + c1_sign * (low_speed_scale / tau_e) * D_mu * va / V_tip + (B_lat / tau_e) * d_lat;

  const double X_mr = -T_mr * a1, Y_mr = T_mr * b1, Z_mr = -T_mr;
  const double hub_stiffness = P.K_beta_N_m_rad + T_mr * P.h_mr_m;
  const double L_mr = hub_stiffness * b1, M_mr = hub_stiffness * a1;

  // 5. Fuselage (3.6), wake factor (3.7), horizontal stabilizer (3.8).
  const double w_f = C.c3_fuselage_downwash_minus_sign ? wa - V_imr : wa + V_imr;  // [C3]
  const double V_inf = std::sqrt(ua * ua + va * va + w_f * w_f);
  const double X_fus = -0.5 * rho * P.S_x_fus_m2 * ua * V_inf;
  const double Y_fus = -0.5 * rho * P.S_y_fus_m2 * va * V_inf;
  const double Z_fus = -0.5 * rho * P.S_z_fus_m2 * w_f * V_inf;

  double K_lambda = 0.0;
  if (V_imr > wa) {
    const double s = ua / (V_imr - wa);
    const double gi = P.g_i(), gf = P.g_f();
    if (s <= gi) K_lambda = 0.0;
    else if (s >= gf) K_lambda = 1.5;
    else K_lambda = 1.5 * (s - gi) / (gf - gi);
  }

  const double w_ht = wa + P.l_ht_m * qr - K_lambda * V_imr;
  const double c2_sign = C.c2_stabilizer_lift_minus_sign ? -1.0 : 1.0;  // [C2]
  double Z_ht = c2_sign * 0.5 * rho * P.S_ht_m2 * (P.C_La_ht_1_rad * std::fabs(ua) * w_ht + std::fabs(w_ht) * w_ht);
  const double Z_ht_lim = 0.5 * rho * P.S_ht_m2 * (ua * ua + w_ht * w_ht);
  Z_ht = clampd(Z_ht, -Z_ht_lim, Z_ht_lim);
  const double M_ht = Z_ht * P.l_ht_m;

  // 6. Tail rotor (3.9, Option A) and vertical fin (3.10).
  const double V_tip_tr = P.n_tr * Omega_g * P.R_tr_m;
  const double A_tr = P.A_tr_m2();
  const double f_t = P.f_t();
  const double w_tr = wa + P.l_tr_m * qr - K_lambda * V_imr;
  const double V_inf_tr = std::sqrt(ua * ua + w_tr * w_tr);
  const double mu_tr = C.c5_tail_mu_square_root ? V_inf_tr / V_tip_tr : (ua * ua + w_tr * w_tr) / V_tip_tr;  // [C5]
  const double v_tr = va - P.l_tr_m * rr + P.h_tr_m * pr;
  const double mu_z_tr = v_tr / V_tip_tr;
  const double U_eq = mu_tr * P.n_tr * P.Omega_nom_rad_s * P.R_tr_m;
  const double rho_ratio = rho / P.tail_table.reference_density_kg_m3;
  const double Y_dr = interp(P.tail_table.U_eq_m_s, P.tail_table.Y_dr_m_s2_rad, U_eq) * speed_ratio * speed_ratio * rho_ratio;
  const double Y_v = interp(P.tail_table.U_eq_m_s, P.tail_table.Y_v_1_s, U_eq) * speed_ratio * rho_ratio;
  const double tail_q = f_t * rho * V_tip_tr * V_tip_tr * A_tr;  // thrust at C_T^tr = 1
  const double Y_max = P.C_T_max_tr * tail_q * low_speed_scale;
  const double Y_tr = clampd(m * Y_dr * d_r + m * Y_v * v_tr, -Y_max, Y_max);
  const double N_tr = -Y_tr * P.l_tr_m;
  const double L_tr = Y_tr * P.h_tr_m;
  const double sigma_tr = P.sigma_tr();
  const double C_T_tr = -Y_tr / tail_q;
  const double lambda0_tr = mu_z_tr - 2.0 * (2.0 * C_T_tr / (P.a_tr_1_rad * sigma_tr) - d_r * (1.0 / 3.0 + mu_tr * mu_tr / 2.0));
  const double V_itr = lambda0_tr * V_tip_tr * std::sqrt(low_speed_scale);
  const double C_Q_tr = C_T_tr * (lambda0_tr - mu_z_tr) + (P.C_D0_tr * sigma_tr / 8.0) * (1.0 + 7.0 * mu_tr * mu_tr / 3.0);
  const double Q_tr = C_Q_tr * rho * V_tip_tr * V_tip_tr * A_tr * P.R_tr_m * low_speed_scale;

  const double v_vf = va - P.eps_vf_tr * V_itr - P.l_tr_m * rr;
  double Y_vf = -0.5 * rho * P.S_vf_m2 * (P.C_La_vf_1_rad * V_inf_tr + std::fabs(v_vf)) * v_vf;
  const double Y_vf_lim = 0.5 * rho * P.S_vf_m2 * (V_inf_tr * V_inf_tr + v_vf * v_vf);
  Y_vf = clampd(Y_vf, -Y_vf_lim, Y_vf_lim);
  const double N_vf = -Y_vf * P.l_tr_m;
  const double L_vf = Y_vf * P.h_tr_m;

  // 7. Engine (3.11); load force and moment (6.1); skid contact (project model).
  const double P_e = P.P_idle_W + (P.P_max_W - P.P_idle_W) * clampd(cmd.d_t, 0.0, 1.0);
  const double Q_e = P_e / std::fmax(Omega, P.Omega_min_rad_s);

  const Eigen::Vector3d r_joint(0.0, 0.0, P.l_joint_m);  // FRD
  Eigen::Vector3d F_load_W = extra_force_world_n;
  if (hook.attached) {
    // Joint state from this stage's own state, node 1 extrapolated to the stage time.
    const physics::PointState joint{flip_yz(x.segment<3>(kPn) + R * r_joint), flip_yz(R * (vB + wB.cross(r_joint)))};
    F_load_W += physics::hook_force_on_joint(hook.spring, joint, physics::extrapolate(hook.node1_world, tau_s));
  }
  const Eigen::Vector3d F_load_B = R.transpose() * flip_yz(F_load_W);
  const Eigen::Vector3d M_load_B = r_joint.cross(F_load_B);

  Eigen::Vector3d F_ground_B = Eigen::Vector3d::Zero(), M_ground_B = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 2 * kNumSkidContacts, 1> bristle_dot = Eigen::Matrix<double, 2 * kNumSkidContacts, 1>::Zero();
  double ground_N_total = 0.0;
  if (P.ground.enabled) {
    const GroundContactParams& g = P.ground;
    const double ground_z_ned = -g.ground_height_world_m;
    for (int i = 0; i < kNumSkidContacts; ++i) {
      const Eigen::Vector3d r = contact_point_frd(P, i);
      const Eigen::Vector3d pc = x.segment<3>(kPn) + R * r;
      const double depth = pc.z() - ground_z_ned;
      if (depth <= 0.0) continue;  // airborne point: no force, bristle frozen (projected to 0 after the step)
      const Eigen::Vector3d vc = R * (vB + wB.cross(r));
      const double N = skid_normal_force(g, depth, vc.z());
      const Eigen::Vector2d z_br = x.segment<2>(kSkid + 2 * i);
      const Eigen::Vector2d vt = vc.head<2>();
      Eigen::Vector2d Ft = -(g.k_tangential_N_m * z_br + g.c_tangential_N_s_m * vt);
      const double Ft_max = g.friction_coefficient * N;
      const double Ft_norm = Ft.norm();
      if (Ft_norm > Ft_max) Ft *= (Ft_max > 0.0 ? Ft_max / Ft_norm : 0.0);
      bristle_dot.segment<2>(2 * i) = vt;
      const Eigen::Vector3d F_N(Ft.x(), Ft.y(), -N);  // normal force pushes up (-z_N)
      const Eigen::Vector3d F_B = R.transpose() * F_N;
      F_ground_B += F_B;
      M_ground_B += r.cross(F_B);
      ground_N_total += N;
    }
  }

  // 8. Sums and rigid body (3.13), then Omega_dot with this r_dot (3.11).
  const Eigen::Vector3d g_B = R.transpose() * Eigen::Vector3d(0.0, 0.0, env.g_m_s2);
  const double X = X_mr + X_fus + F_load_B.x() + F_ground_B.x();
  const double Y = Y_mr + Y_fus + Y_tr + Y_vf + F_load_B.y() + F_ground_B.y();
  const double Z = Z_mr + Z_fus + Z_ht + F_load_B.z() + F_ground_B.z();
  const double L = L_mr + L_vf + L_tr + M_load_B.x() + M_ground_B.x();
  const double M = M_mr + M_ht + M_load_B.y() + M_ground_B.y();
  const double N = -Q_e + N_vf + N_tr + M_load_B.z() + M_ground_B.z();

  StateVector xd;
  xd.segment<3>(kPn) = R * vB;
  xd[kVb + 0] = v * rr - w * qr + g_B.x() + X / m;
  xd[kVb + 1] = w * pr - u * rr + g_B.y() + Y / m;
  xd[kVb + 2] = u * qr - v * pr + g_B.z() + Z / m;
  const double p_dot = (qr * rr * (P.Iyy_kg_m2 - P.Izz_kg_m2) + L) / P.Ixx_kg_m2;
  const double q_dot = (pr * rr * (P.Izz_kg_m2 - P.Ixx_kg_m2) + M) / P.Iyy_kg_m2;
  const double r_dot = (pr * qr * (P.Ixx_kg_m2 - P.Iyy_kg_m2) + N) / P.Izz_kg_m2;
  xd[kQuat + 0] = -(q[1] * pr + q[2] * qr + q[3] * rr) / 2.0;
  xd[kQuat + 1] = (q[0] * pr + q[2] * rr - q[3] * qr) / 2.0;
  xd[kQuat + 2] = (q[0] * qr + q[3] * pr - q[1] * rr) / 2.0;
  xd[kQuat + 3] = (q[0] * rr + q[1] * qr - q[2] * pr) / 2.0;
  xd[kWb + 0] = p_dot;
  xd[kWb + 1] = q_dot;
  xd[kWb + 2] = r_dot;
  xd[kA1] = a1_dot;
  xd[kB1] = b1_dot;
  const double c4_sign = C.c4_rotor_speed_minus_r_dot ? -1.0 : 1.0;  // [C4]
  xd[kOmega] = c4_sign * r_dot + (Q_e - Q_mr - P.n_tr * Q_tr) / P.I_rot_kg_m2;

  // 9. Servos (3.12): command -> (already saturated) -> transfer function.
  const double wn = P.swash_w_n_rad_s, zeta = P.swash_zeta, wp = P.swash_w_p_rad_s;
  const double cs[3] = {cmd.d_col_rad, cmd.d_lat_rad, cmd.d_lon_rad};
  const int base[3] = {kServoCol, kServoLat, kServoLon};
  for (int i = 0; i < 3; ++i) {
    const int b = base[i];
    xd[b] = x[b + 1];
    xd[b + 1] = wn * wn * (cs[i] - x[b]) - 2.0 * zeta * wn * x[b + 1];
    xd[b + 2] = -wp * x[b + 2] + x[b];
  }
  const double wt = P.tail_w_n_rad_s;
  xd[kServoTr] = x[kServoTr + 1];
  xd[kServoTr + 1] = wt * wt * (cmd.d_r_cmd_rad - x[kServoTr]) - 2.0 * P.tail_zeta * wt * x[kServoTr + 1];
  xd.segment<2 * kNumSkidContacts>(kSkid) = bristle_dot;

  if (diag) {
    diag->mu = mu;
    diag->mu_z = mu_z;
    diag->lambda0 = lambda0;
    diag->C_T = C_T;
    diag->T_mr_N = T_mr;
    diag->V_imr_m_s = V_imr;
    diag->C_Q = C_Q;
    diag->Q_mr_N_m = Q_mr;
    diag->K_lambda = K_lambda;
    diag->Z_fus_N = Z_fus;
    diag->Z_ht_N = Z_ht;
    diag->Y_tr_N = Y_tr;
    diag->Y_vf_N = Y_vf;
    diag->V_itr_m_s = V_itr;
    diag->C_T_tr = C_T_tr;
    diag->Q_tr_N_m = Q_tr;
    diag->Q_e_N_m = Q_e;
    diag->P_e_W = P_e;
    diag->load_force_world_n = F_load_W;
    diag->force_body_frd_n = Eigen::Vector3d(X, Y, Z);
    diag->moment_body_frd_n_m = Eigen::Vector3d(L, M, N);
    diag->ground_normal_force_N = ground_N_total;
    diag->inflow_iterations = inflow.iterations;
  }
  return xd;
}

// --------------------------------------------------------------------------------------------
StepResult step(const Params& P, const State& s, const ServoInputs& cmd_in, const Environment& env,
                const HookInput& hook, double h) {
  const ServoInputs cmd = saturate(P, cmd_in);
  const double lam = s.lambda0_warm;  // same warm start for all four stages (Section 3.2)
  ModelDiagnostics d1, d2, d3, d4;
  const StateVector& x0 = s.x;
  const StateVector k1 = state_derivative(P, x0, lam, cmd, env, hook, 0.0, Eigen::Vector3d::Zero(), &d1);
  const StateVector k2 = state_derivative(P, x0 + 0.5 * h * k1, lam, cmd, env, hook, 0.5 * h, Eigen::Vector3d::Zero(), &d2);
  const StateVector k3 = state_derivative(P, x0 + 0.5 * h * k2, lam, cmd, env, hook, 0.5 * h, Eigen::Vector3d::Zero(), &d3);
  const StateVector k4 = state_derivative(P, x0 + h * k3, lam, cmd, env, hook, h, Eigen::Vector3d::Zero(), &d4);

  StepResult out;
  out.state.x = x0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  out.state.lambda0_warm = d4.lambda0;
  out.load_force_world_n = (d1.load_force_world_n + 2.0 * d2.load_force_world_n + 2.0 * d3.load_force_world_n +
                            d4.load_force_world_n) / 6.0;

  StateVector& x = out.state.x;
  x.segment<4>(kQuat) /= x.segment<4>(kQuat).norm();

  // Skid bristles: return mapping onto the friction cone |k_t z| <= mu N at the new state
  // (N elastic part only), so a sliding point carries at most the Coulomb force and an
  // airborne point forgets its deflection.
  if (P.ground.enabled) {
    const GroundContactParams& g = P.ground;
    const Eigen::Matrix3d R = rotation_from_quat(x.segment<4>(kQuat));
    const double ground_z_ned = -g.ground_height_world_m;
    for (int i = 0; i < kNumSkidContacts; ++i) {
      const Eigen::Vector3d pc = x.segment<3>(kPn) + R * contact_point_frd(P, i);
      const double depth = pc.z() - ground_z_ned;
      const double z_max = depth > 0.0 ? g.friction_coefficient * g.k_normal_N_m * depth / g.k_tangential_N_m : 0.0;
      Eigen::Ref<Eigen::Vector2d> z = x.segment<2>(kSkid + 2 * i);
      const double zn = z.norm();
      if (zn > z_max) z *= (z_max > 0.0 ? z_max / zn : 0.0);
    }
  }
  return out;
}

// --------------------------------------------------------------------------------------------
physics::PointState joint_state_world(const Params& P, const State& s) {
  Eigen::Vector4d q = s.x.segment<4>(kQuat);
  q /= q.norm();
  const Eigen::Matrix3d R = rotation_from_quat(q);
  const Eigen::Vector3d r_joint(0.0, 0.0, P.l_joint_m);
  physics::PointState j;
  j.p_world_m = flip_yz(s.x.segment<3>(kPn) + R * r_joint);
  j.v_world_m_s = flip_yz(R * (s.x.segment<3>(kVb) + s.x.segment<3>(kWb).cross(r_joint)));
  return j;
}

Outputs world_outputs(const Params& P, const State& s, const Eigen::Vector3d& load_force_world_n) {
  Outputs o;
  Eigen::Vector4d q = s.x.segment<4>(kQuat);
  q /= q.norm();
  const Eigen::Matrix3d R = rotation_from_quat(q);
  o.p_world_m = flip_yz(s.x.segment<3>(kPn));
  o.v_world_m_s = flip_yz(R * s.x.segment<3>(kVb));
  o.q_world_body = quat_world_from_ned(q);
  o.omega_body_rad_s = flip_yz(s.x.segment<3>(kWb));
  const Eigen::Vector3d e = euler_from_quat(q);
  o.phi_rad = e[0];
  o.theta_rad = -e[1];
  o.psi_rad = -e[2];
  const physics::PointState j = joint_state_world(P, s);
  o.joint_p_world_m = j.p_world_m;
  o.joint_v_world_m_s = j.v_world_m_s;
  o.rotor_speed_rad_s = s.x[kOmega];
  o.load_force_world_n = load_force_world_n;
  skid_normal_total(P, s.x, o.ground_normal_force_N, o.weight_on_skids);
  return o;
}

// --------------------------------------------------------------------------------------------
InitialCondition initial_state_on_ground(const Params& P, const Environment& env, double x_world_m, double y_world_m,
                                         double psi_world_rad, double Omega_idle_rad_s) {
  if (!P.ground.enabled) throw std::invalid_argument("initial_state_on_ground: ground contact is disabled in the parameters");
  const double Omega = Omega_idle_rad_s > 0 ? Omega_idle_rad_s : P.Omega_nom_rad_s;
  InitialCondition ic;
  StateVector& x = ic.state.x;
  x.setZero();
  // Level attitude, heading psi_W (NED yaw = -psi_W).
  x.segment<4>(kQuat) = quat_from_euler(0.0, 0.0, -psi_world_rad);
  // Static skid deflection: each of the 4 points carries m g / 4 (the idle rotor, flat pitch
  // in still air, makes no thrust).
  double skid_height = 0.0;
  for (int i = 0; i < kNumSkidContacts; ++i) skid_height += -P.ground.contact_points_body_flu_m[i].z() / kNumSkidContacts;
  const double deflection = P.m_kg * env.g_m_s2 / (kNumSkidContacts * P.ground.k_normal_N_m);
  const double z_world = P.ground.ground_height_world_m + skid_height - deflection;
  x.segment<3>(kPn) = flip_yz(Eigen::Vector3d(x_world_m, y_world_m, z_world));
  x[kOmega] = Omega;
  ic.state.lambda0_warm = P.lambda0_first_call;

  // Idle inputs: flat collective and cyclic; solve (d_r_cmd, d_t) so that the rotor speed
  // holds and the aerodynamic yaw moment vanishes (the skids then carry no yaw load).
  ServoInputs in;
  in.d_r_cmd_rad = 0.0;
  in.d_t = 0.3;
  for (int it = 0; it < 30; ++it) {
    auto residual = [&](const ServoInputs& c) {
      StateVector xs = x;
      set_servos_at_rest(P, c, xs);
      ModelDiagnostics dg;
      const StateVector xd = state_derivative(P, xs, ic.state.lambda0_warm, c, env, HookInput{}, 0.0,
                                              Eigen::Vector3d::Zero(), &dg);
      // Aerodynamic yaw moment and rotor acceleration (ground forces are zero here: bristles
      // undeflected, velocities zero).
      return Eigen::Vector2d(xd[kWb + 2], xd[kOmega]);
    };
    const Eigen::Vector2d r0 = residual(in);
    if (r0.cwiseAbs().maxCoeff() < 1e-12) break;
    Eigen::Matrix2d J;
    const double hstep = 1e-6;
    ServoInputs a = in;
    a.d_r_cmd_rad += hstep;
    J.col(0) = (residual(a) - r0) / hstep;
    a = in;
    a.d_t += hstep;
    J.col(1) = (residual(a) - r0) / hstep;
    const Eigen::Vector2d dx = J.fullPivLu().solve(-r0);
    in.d_r_cmd_rad += dx[0];
    in.d_t += dx[1];
  }
  ic.inputs = saturate(P, in);
  set_servos_at_rest(P, ic.inputs, x);
  return ic;
}

}  // namespace tandem::helicopter
