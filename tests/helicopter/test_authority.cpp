// Thrust authority (authority.hpp) and the adaptation stage's authority bound
// (AdaptationGains::authority_bound, docs/strong-wind.md).
#include <gtest/gtest.h>

#include <cmath>

#include "heli_test_util.hpp"
#include "tandem/helicopter/authority.hpp"

using namespace heli_test;

TEST(HeliAuthority, ThrustLimitsFromTheModelParameters) {
  const Params& P = params();
  const Environment env = project_env();
  const ThrustAuthority a = thrust_authority(P, env, 0.0, 0.0);
  // C_T,max rho pi R^2 (Omega R)^2, from the parameters directly.
  const double V_tip = P.Omega_nom_rad_s * P.R_mr_m;
  EXPECT_NEAR(a.thrust_ct_max_n, P.C_T_max * env.rho_kg_m3 * M_PI * P.R_mr_m * P.R_mr_m * V_tip * V_tip, 1e-9);
  // Full collective in hover inflow makes more than the hover trim's thrust, less than C_T,max's.
  const TrimResult hover = solve_trim(P, env);
  EXPECT_GT(a.thrust_full_collective_n, 1.5 * hover.diag.T_mr_N);
  EXPECT_LT(a.thrust_full_collective_n, a.thrust_ct_max_n);
  EXPECT_EQ(a.thrust_max_n, std::fmin(a.thrust_ct_max_n, a.thrust_full_collective_n));
  EXPECT_EQ(a.thrust_usable_n, a.thrust_max_n);
  // Geometry: tilt and horizontal acceleration of the same usable thrust.
  EXPECT_TRUE(a.can_hover);
  EXPECT_NEAR(a.vertical_n, P.m_kg * env.g_m_s2, 1e-12);
  EXPECT_NEAR(a.a_horizontal_max_m_s2, env.g_m_s2 * std::tan(a.tilt_max_rad), 1e-9);
  // A heavier pull and a reserve both leave less to tilt; too heavy: cannot hover, no authority.
  const ThrustAuthority loaded = thrust_authority(P, env, 20.0, 0.15);
  EXPECT_NEAR(loaded.thrust_usable_n, 0.85 * a.thrust_max_n, 1e-9);
  EXPECT_LT(loaded.tilt_max_rad, a.tilt_max_rad);
  EXPECT_LT(loaded.a_horizontal_max_m_s2, a.a_horizontal_max_m_s2);
  const ThrustAuthority heavy = thrust_authority(P, env, a.thrust_max_n, 0.0);
  EXPECT_FALSE(heavy.can_hover);
  EXPECT_EQ(heavy.a_horizontal_max_m_s2, 0.0);
  EXPECT_EQ(heavy.tilt_max_rad, 0.0);
  EXPECT_THROW(thrust_authority(P, env, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(thrust_authority(P, env, 0.0, -0.1), std::invalid_argument);
  // authority_for_vertical is the same geometry for a usable thrust already known.
  const ThrustAuthority again = authority_for_vertical(loaded, P.m_kg, P.m_kg * env.g_m_s2 + 20.0);
  EXPECT_EQ(again.a_horizontal_max_m_s2, loaded.a_horizontal_max_m_s2);
  EXPECT_EQ(again.tilt_max_rad, loaded.tilt_max_rad);
}

TEST(HeliAuthority, TheBoundIsWithinWhatTheModelCanTrim) {
  // A static horizontal pull of the whole bound's acceleration with the shipped reserve (no
  // wind): the trim exists and its collective stays inside the servo range, so the bound the
  // adaptation stage uses does not promise more than the model can fly in hover inflow.
  const Params& P = params();
  const Environment env = project_env();
  const ThrustAuthority a = thrust_authority(P, env, 0.0, gains().thrust_reserve);
  TrimRequest rq;
  rq.load_force_world_n = Eigen::Vector3d(P.m_kg * a.a_horizontal_max_m_s2, 0, 0);
  const TrimResult t = solve_trim(P, env, rq);
  ASSERT_TRUE(t.converged) << t.max_residual;
  EXPECT_LT(t.inputs.d_col_rad, P.d_col_max_rad);
  EXPECT_GT(t.inputs.d_col_rad, solve_trim(P, env).inputs.d_col_rad);
}

TEST(HeliAuthority, AdaptationBoundLetsTheMeasuredLoadThroughAndClampsThePi) {
  const Environment env = project_env();
  const Feedforward ff = feedforward_from_trim(solve_trim(params(), env), env);
  TrimRequest rq;
  const Outputs y0 = world_outputs(params(), solve_trim(params(), env, rq).state);
  AdaptationGains on = gains();
  on.load_ff_filter_time_constant_s = 0.0;  // one sample: the feed-forward unfiltered
  on.dob_enabled = false;
  on.cmd_ff_enabled = false;
  on.load_ff_flap_correction = false;
  ASSERT_TRUE(on.authority_bound);  // shipped on
  AdaptationGains off = on;
  off.authority_bound = false;
  // A 45 N pull towards -x (the cable in a strong wind): the load feed-forward asks 45 / 8.2 =
  // 5.5 m/s^2 forward at heading 0, beyond the spec's a_max of 4.
  Outputs y = y0;
  y.load_force_world_n = Eigen::Vector3d(-45.0, 0, 0);
  AdaptationStage a_on(params(), on, ff), a_off(params(), off, ff);
  a_on.update(VelocityCommand{}, y);
  a_off.update(VelocityCommand{}, y);
  EXPECT_NEAR(a_on.diagnostics().a_f, 45.0 / params().m_kg, 1e-9);
  EXPECT_FALSE(a_on.diagnostics().acceleration_clamped);
  EXPECT_GT(a_on.diagnostics().a_sum_max, 8.0);
  EXPECT_GT(a_on.diagnostics().att_max_rad, 40 * kDeg);
  EXPECT_EQ(a_off.diagnostics().a_f, on.a_max_m_s2);
  EXPECT_TRUE(a_off.diagnostics().acceleration_clamped);
  EXPECT_EQ(a_off.diagnostics().att_max_rad, on.att_max_rad);
  // The velocity PI alone stays at the spec's a_max: a 20 m/s error with no load.
  VelocityCommand c;
  c.v_world_m_s = Eigen::Vector3d(20.0, 0, 0);
  AdaptationStage b(params(), on, ff);
  b.update(c, y0);
  EXPECT_TRUE(b.diagnostics().pi_clamped);
  EXPECT_EQ(b.diagnostics().a_f, on.a_max_m_s2);
  EXPECT_FALSE(b.diagnostics().acceleration_clamped);
  EXPECT_EQ(b.to_vector()[0], 0.0);  // and its integral does not wind up
  b.update(c, y0);
  EXPECT_EQ(b.to_vector()[0], 0.0);
}
