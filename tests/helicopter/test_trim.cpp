// Trims against helicopter-model.md Section 7.2 (sea level) and 7.3 (project environment),
// T5 (wind equivalence) and T10 (static load). "Within 1 %" is relative to the table value,
// with an absolute floor of half a unit of the last printed digit for values that are zero or tiny.

#include <cstdio>

#include "heli_test_util.hpp"

using namespace heli_test;

namespace {
struct Row {
  double U, d_col, d_lat, d_lon, d_r_cmd, d_t, phi_deg, theta_deg, a1_or_b1, P_W;
};
// Section 7.2 forward flight, no wind, level, psi = 0 (the 9th column is a1).
const Row kSeaLevel[] = {
    {0, 0.09991, 0.00196, 0, 0.0790, 0.574, 4.90, 0.00, 0, 1148},
    {2.5, 0.09615, 0.00193, -0.00028, 0.0852, 0.563, 4.81, -0.50, -0.00044, 1126},
    {5, 0.08761, 0.00182, -0.00076, 0.0807, 0.534, 4.56, -1.21, -0.00178, 1068},
    {10, 0.07923, 0.00173, -0.00222, 0.0733, 0.508, 4.29, -4.10, -0.00666, 1016},
    {14.5, 0.08982, 0.00187, -0.00381, 0.0787, 0.556, 4.54, -8.56, -0.01175, 1111},
    {20, 0.12511, 0.00233, -0.00748, 0.1136, 0.719, 5.32, -15.69, -0.02403, 1439},
};

void print_row(const char* label, const TrimResult& t) {
  std::printf("  %-34s d_col %.5f d_lat %.5f d_lon %+.5f d_r_cmd %.4f d_t %.4f phi %+.2f theta %+.2f a1 %+.5f b1 %.5f P %.0f W  (res %.1e)\n",
              label, t.inputs.d_col_rad, t.inputs.d_lat_rad, t.inputs.d_lon_rad, t.inputs.d_r_cmd_rad, t.inputs.d_t,
              t.phi_rad / kDeg, t.theta_rad / kDeg, t.a1_rad, t.b1_rad, t.diag.P_e_W, t.max_residual);
}

void expect_row(const TrimResult& t, const Row& r, bool a1_column) {
  const double rel = 0.01;
  // absolute floors: half a unit of the table's last printed digit
  EXPECT_TRUE(near_rel(t.inputs.d_col_rad, r.d_col, rel, 5e-6)) << "d_col U=" << r.U;
  EXPECT_TRUE(near_rel(t.inputs.d_lat_rad, r.d_lat, rel, 5e-6)) << "d_lat U=" << r.U;
  EXPECT_TRUE(near_rel(t.inputs.d_lon_rad, r.d_lon, rel, 5e-6)) << "d_lon U=" << r.U;
  EXPECT_TRUE(near_rel(t.inputs.d_r_cmd_rad, r.d_r_cmd, rel, 5e-5)) << "d_r_cmd U=" << r.U;
  EXPECT_TRUE(near_rel(t.inputs.d_t, r.d_t, rel, 5e-4)) << "d_t U=" << r.U;
  EXPECT_TRUE(near_rel(t.phi_rad / kDeg, r.phi_deg, rel, 5e-3)) << "phi U=" << r.U;
  EXPECT_TRUE(near_rel(t.theta_rad / kDeg, r.theta_deg, rel, 5e-3)) << "theta U=" << r.U;
  if (a1_column) {
    EXPECT_TRUE(near_rel(t.a1_rad, r.a1_or_b1, rel, 5e-6)) << "a1 U=" << r.U;
  } else {
    EXPECT_TRUE(near_rel(t.b1_rad, r.a1_or_b1, rel, 5e-6)) << "b1";
  }
  if (r.P_W > 0) {
    EXPECT_TRUE(near_rel(t.diag.P_e_W, r.P_W, rel, 0.5)) << "P U=" << r.U;
  }
}
}  // namespace

TEST(HeliTrim, SeaLevelForwardFlightTable72) {
  std::printf("Section 7.2 trims measured (sea level, rho 1.225, g 9.81):\n");
  for (const Row& r : kSeaLevel) {
    TrimRequest rq;
    rq.v_ground_world_m_s = Eigen::Vector3d(r.U, 0, 0);
    const TrimResult t = solve_trim(params(), sea_level(), rq);
    ASSERT_TRUE(t.converged) << "U=" << r.U << " residual " << t.max_residual;
    EXPECT_LT(t.max_residual, 1e-10);  // trim residual accelerations
    char label[32];
    std::snprintf(label, sizeof label, "U = %.1f m/s", r.U);
    print_row(label, t);
    expect_row(t, r, true);
  }
}

TEST(HeliTrim, SeaLevelHoverDetailsTable72) {
  const TrimResult t = solve_trim(params(), sea_level());
  ASSERT_TRUE(t.converged);
  EXPECT_TRUE(near_rel(t.inputs.d_col_rad, 0.099905, 1e-4, 0));
  EXPECT_TRUE(near_rel(t.inputs.d_lat_rad, 0.0019635, 1e-4, 0));
  EXPECT_TRUE(near_rel(t.d_r_actual_rad, 0.178952, 1e-4, 0));
  EXPECT_TRUE(near_rel(t.inputs.d_t, 0.57382, 1e-4, 0));
  EXPECT_TRUE(near_rel(t.phi_rad, 0.0855808, 1e-4, 0));
  EXPECT_TRUE(near_rel(t.b1_rad, 0.0082465, 1e-4, 0));
  const Eigen::Vector4d q = t.state.quat_ned_frd();
  EXPECT_TRUE(q.isApprox(Eigen::Vector4d(0.9990846, 0.0427774, 0, 0), 1e-6));
  const ModelDiagnostics& d = t.diag;
  EXPECT_TRUE(near_rel(d.T_mr_N, 81.957, 1e-4, 0));
  EXPECT_TRUE(near_rel(d.lambda0, 0.034292, 1e-4, 0));
  EXPECT_TRUE(near_rel(d.V_imr_m_s, 4.438, 2e-4, 0));
  EXPECT_TRUE(near_rel(d.Q_mr_N_m, 6.467, 2e-4, 0));
  EXPECT_TRUE(near_rel(d.Q_tr_N_m, 0.0869, 1e-3, 0));
  EXPECT_TRUE(near_rel(d.Q_e_N_m, 6.872, 2e-4, 0));
  EXPECT_TRUE(near_rel(d.P_e_W, 1148, 1e-3, 0));
  EXPECT_TRUE(near_rel(d.Y_tr_N, -7.557, 2e-4, 0));
  EXPECT_TRUE(near_rel(d.Z_fus_N, 1.810, 1e-3, 0));
  EXPECT_TRUE(near_rel(d.Y_vf_N, 0.005, 0.1, 0));
  EXPECT_TRUE(near_rel(d.V_itr_m_s, 4.28, 2e-3, 0));
  EXPECT_TRUE(near_rel(d.C_T_tr, 0.01367, 1e-3, 0));
  EXPECT_EQ(t.theta_rad, 0.0);
}

TEST(HeliTrim, ProjectEnvironmentTable73) {
  const Environment env = project_env();
  std::printf("Section 7.3 trims measured (rho 1.151, g 9.7917):\n");
  {
    const TrimResult t = solve_trim(params(), env);
    ASSERT_TRUE(t.converged);
    print_row("hover", t);
    expect_row(t, Row{0, 0.10452, 0.00191, 0, 0.0848, 0.5566, 4.77, 0.00, 0.00800, 1113}, false);
    EXPECT_TRUE(near_rel(t.diag.T_mr_N, 81.82, 1e-3, 0));
    // The 7.3 note prints lambda0 = 0.03530; hover momentum theory at its own T = 81.82 N gives
    // sqrt(C_T / (2 eta_w)) = 0.035347 (README: spec discrepancy), which is what is checked.
    const Params& P = params();
    const double V_tip = P.Omega_nom_rad_s * P.R_mr_m;
    const double C_T = 81.82 / (env.rho_kg_m3 * V_tip * V_tip * kPi * P.R_mr_m * P.R_mr_m);
    EXPECT_TRUE(near_rel(t.diag.lambda0, std::sqrt(C_T / (2 * P.eta_w)), 2e-4, 0));
    EXPECT_TRUE(near_rel(t.diag.lambda0, 0.03530, 2e-3, 0));
    EXPECT_TRUE(near_rel(t.diag.Q_mr_N_m, 6.27, 2e-3, 0));
  }
  {
    // T10: 1 kg static load at the joint, F_l,N = [0, 0, 9.7917] = F_l,W [0, 0, -9.7917].
    TrimRequest rq;
    rq.load_force_world_n = Eigen::Vector3d(0, 0, -1.0 * env.g_m_s2);
    const TrimResult t = solve_trim(params(), env, rq);
    ASSERT_TRUE(t.converged);
    print_row("hover, 1 kg static load at joint", t);
    expect_row(t, Row{0, 0.11398, 0.00244, 0, 0.0975, 0.5948, 4.38, 0.00, 0.01027, 0}, false);
  }
  {
    Environment windy = env;
    windy.wind_world_m_s = Eigen::Vector3d(5.5, 0, 0);
    const TrimResult t = solve_trim(params(), windy);
    ASSERT_TRUE(t.converged);
    print_row("at rest, wind 5.5 m/s along +x_W", t);
    expect_row(t, Row{0, 0.09057, 0.00175, 0.00035, 0.0840, 0.5107, 4.37, 1.47, 0.00734, 0}, false);
  }
}

// T5: trim at rest in wind [+3, 0, 0] equals trim flying at -3 m/s in still air.
TEST(HeliTrim, T5WindEquivalence) {
  Environment windy = sea_level();
  windy.wind_world_m_s = Eigen::Vector3d(3, 0, 0);  // N and W share the x axis
  const TrimResult a = solve_trim(params(), windy);
  TrimRequest back;
  back.v_ground_world_m_s = Eigen::Vector3d(-3, 0, 0);
  const TrimResult b = solve_trim(params(), sea_level(), back);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_NEAR(a.inputs.d_col_rad, b.inputs.d_col_rad, 1e-10);
  EXPECT_NEAR(a.inputs.d_lat_rad, b.inputs.d_lat_rad, 1e-10);
  EXPECT_NEAR(a.inputs.d_lon_rad, b.inputs.d_lon_rad, 1e-10);
  EXPECT_NEAR(a.inputs.d_r_cmd_rad, b.inputs.d_r_cmd_rad, 1e-10);
  EXPECT_NEAR(a.inputs.d_t, b.inputs.d_t, 1e-10);
  EXPECT_NEAR(a.phi_rad, b.phi_rad, 1e-10);
  EXPECT_NEAR(a.theta_rad, b.theta_rad, 1e-10);
  EXPECT_NEAR(a.a1_rad, b.a1_rad, 1e-10);
  EXPECT_NEAR(a.b1_rad, b.b1_rad, 1e-10);
  EXPECT_NEAR(a.inputs.d_col_rad, 0.09459, 5e-6);
  EXPECT_NEAR(a.theta_rad / kDeg, 0.654, 5e-4);
}

TEST(HeliTrim, HoverTrimInitialStateIsAnEquilibriumNearTheGround) {
  // Used by shells as "in hover trim": 2 m up, heading 1 rad, ground contact active but not touching.
  const InitialCondition ic = initial_state_hover_trim(params(), project_env(), Eigen::Vector3d(5, -3, 2.0), 1.0);
  const Outputs y0 = world_outputs(params(), ic.state);
  EXPECT_TRUE(y0.p_world_m.isApprox(Eigen::Vector3d(5, -3, 2.0), 1e-14));
  EXPECT_NEAR(y0.psi_rad, 1.0, 1e-12);
  EXPECT_FALSE(y0.weight_on_skids);
  State s = ic.state;
  for (int k = 0; k < 1000; ++k) s = step(params(), s, ic.inputs, project_env(), HookInput{}).state;
  EXPECT_LT((world_outputs(params(), s).p_world_m - y0.p_world_m).norm(), 1e-9);
}
