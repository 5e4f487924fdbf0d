// Adaptation stage unit tests (helicopter-model.md Section 8.2-8.5), one sample at a time
// against fixed measurements: bumpless start, the sign of every channel, the heading-frame
// rotation, saturations and anti-windup, the world-frame horizontal integral.
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Geometry>

#include "heli_test_util.hpp"

using namespace heli_test;

namespace {
struct Fixture {
  Environment env = project_env();
  TrimResult trim = solve_trim(params(), env);
  Feedforward ff = feedforward_from_trim(trim, env);
  Outputs hover_at(double psi) const {
    TrimRequest rq;
    rq.psi_world_rad = psi;
    return world_outputs(params(), solve_trim(params(), env, rq).state);
  }
};
}  // namespace

TEST(HeliAdaptation, BumplessStartAtTrim) {
  Fixture f;
  AdaptationStage ad(params(), gains(), f.ff);
  const ServoInputs u = ad.update(VelocityCommand{}, f.hover_at(0.0));
  EXPECT_NEAR(u.d_col_rad, f.trim.inputs.d_col_rad, 1e-9);
  EXPECT_NEAR(u.d_lat_rad, f.trim.inputs.d_lat_rad, 1e-9);
  EXPECT_NEAR(u.d_lon_rad, 0.0, 1e-9);
  EXPECT_NEAR(u.d_r_cmd_rad, f.trim.inputs.d_r_cmd_rad, 1e-9);
  EXPECT_NEAR(u.d_t, f.trim.inputs.d_t, 1e-9);
  EXPECT_FALSE(ad.landed());
}

TEST(HeliAdaptation, ChannelSignsAndHeadingFrame) {
  Fixture f;
  for (double psi : {0.0, 90 * kDeg, -135 * kDeg}) {
    const Outputs y = f.hover_at(psi);
    auto first = [&](const Eigen::Vector3d& v_heading, double psi_dot) {
      AdaptationStage ad(params(), gains(), f.ff);
      VelocityCommand c;
      c.v_world_m_s = Eigen::Vector3d(std::cos(psi) * v_heading.x() - std::sin(psi) * v_heading.y(),
                                      std::sin(psi) * v_heading.x() + std::cos(psi) * v_heading.y(), v_heading.z());
      c.psi_dot_rad_s = psi_dot;
      return ad.update(c, y);
    };
    const ServoInputs base = first(Eigen::Vector3d::Zero(), 0.0);
    // forward -> nose down: longitudinal cyclic forward (d_lon < 0), lateral untouched
    const ServoInputs fwd = first(Eigen::Vector3d(1, 0, 0), 0.0);
    EXPECT_LT(fwd.d_lon_rad, base.d_lon_rad - 1e-3) << psi;
    EXPECT_NEAR(fwd.d_lat_rad, base.d_lat_rad, 1e-9) << psi;
    // left (+y heading frame) -> roll left: d_lat < trim
    const ServoInputs left = first(Eigen::Vector3d(0, 1, 0), 0.0);
    EXPECT_LT(left.d_lat_rad, base.d_lat_rad - 1e-3) << psi;
    EXPECT_NEAR(left.d_lon_rad, base.d_lon_rad, 1e-9) << psi;
    // up -> more collective, more throttle (k_ct), more tail pitch (k_cr)
    const ServoInputs up = first(Eigen::Vector3d(0, 0, 1), 0.0);
    EXPECT_NEAR(up.d_col_rad - base.d_col_rad, 2.0 / (132.0 * std::cos(y.phi_rad) * std::cos(y.theta_rad)), 1e-9);
    EXPECT_NEAR(up.d_t - base.d_t, 3.7 * (up.d_col_rad - base.d_col_rad), 1e-12);
    EXPECT_NEAR(up.d_r_cmd_rad - base.d_r_cmd_rad, 1.1 * (up.d_col_rad - base.d_col_rad), 1e-12);
    // world yaw rate > 0 (CCW, nose left) -> NED r < 0 -> less tail pitch
    const ServoInputs yaw = first(Eigen::Vector3d::Zero(), 0.5);
    EXPECT_LT(yaw.d_r_cmd_rad, base.d_r_cmd_rad - 0.01) << psi;
  }
}

TEST(HeliAdaptation, SaturationAndAntiWindup) {
  Fixture f;
  const Outputs y = f.hover_at(0.0);  // the plant "does not respond": measurements held
  AdaptationStage ad(params(), gains(), f.ff);
  VelocityCommand c;
  c.v_world_m_s = Eigen::Vector3d(10.0, 0, 3.0);
  ServoInputs u;
  for (int i = 0; i < 50000; ++i) u = ad.update(c, y);  // 100 s
  const std::vector<double> I = ad.to_vector();
  const AdaptationGains& g = gains();
  // forward: a_f is clamped from the first sample with a positive error: the integral never moves
  EXPECT_EQ(I[0], 0.0);
  // pitch rate loop: d_lon saturates forward, its integral is frozen within its clamp
  EXPECT_EQ(u.d_lon_rad, -params().d_lon_max_rad);
  EXPECT_LE(std::fabs(g.Kiq * I[4]), params().d_lon_max_rad + 1e-12);
  // climb 3 m/s: the climb integral stops at its own clamp a_max before the collective reaches
  // its stop (0.1045 + (2 * 3 + 4) / 132 / cos = 0.1805 < 0.183)
  EXPECT_NEAR(g.Kzi_1_s2 * I[2], g.a_max_m_s2, 1e-12);
  EXPECT_LT(u.d_col_rad, params().d_col_max_rad);
  {
    // climb 5 m/s: the collective saturates first and the integral freezes below its clamp
    AdaptationStage ad5(params(), gains(), f.ff);
    VelocityCommand c5;
    c5.v_world_m_s = Eigen::Vector3d(0, 0, 5.0);
    ServoInputs u5;
    for (int i = 0; i < 5000; ++i) u5 = ad5.update(c5, y);
    EXPECT_EQ(u5.d_col_rad, params().d_col_max_rad);
    const double I5 = ad5.to_vector()[2];
    EXPECT_LT(g.Kzi_1_s2 * I5, 1.0);
    for (int i = 0; i < 5000; ++i) ad5.update(c5, y);
    EXPECT_EQ(ad5.to_vector()[2], I5);  // frozen: the error would deepen the clamp
  }
  // Outputs never leave their ranges
  EXPECT_GE(u.d_t, 0.0);
  EXPECT_LE(u.d_t, 1.0);
  // Recovery: with the command back to zero the outputs return to the feed-forwards quickly,
  // because nothing wound up beyond its own range.
  const std::vector<double> before = ad.to_vector();
  ServoInputs back;
  for (int i = 0; i < 5; ++i) back = ad.update(VelocityCommand{}, y);
  EXPECT_LT(std::fabs(back.d_col_rad - f.trim.inputs.d_col_rad), 0.04);
  ad.reset();
  for (double v : ad.to_vector()) EXPECT_EQ(v, 0.0);
  EXPECT_NE(before, ad.to_vector());
}

TEST(HeliAdaptation, LandedModeOnTheSkids) {
  Fixture f;
  const InitialCondition ic = initial_state_on_ground(params(), f.env, 0, 0, 0);
  const Outputs y = world_outputs(params(), ic.state);
  ASSERT_TRUE(y.weight_on_skids);
  AdaptationStage ad(params(), gains(), f.ff);
  const ServoInputs parked = ad.update(VelocityCommand{}, y);
  EXPECT_TRUE(ad.landed());
  EXPECT_EQ(parked.d_col_rad, gains().d_col_landed_rad);
  EXPECT_EQ(parked.d_lat_rad, 0.0);
  EXPECT_EQ(parked.d_lon_rad, 0.0);
  VelocityCommand climb;
  climb.v_world_m_s.z() = 0.5;
  const ServoInputs lift = ad.update(climb, y);
  EXPECT_FALSE(ad.landed());
  EXPECT_GT(lift.d_col_rad, f.trim.inputs.d_col_rad);
}

TEST(HeliAdaptation, HorizontalIntegralIsHeldInTheWorldFrame) {
  // Build up the velocity integral with the measurements held at heading 0: a world command of
  // 1 m/s along +x_W (forward) for 5 s, so Int(e) = 5 m along +x_W. Then, with the same
  // integrator state and a zero error, the stage sees the vehicle at heading 0 and at heading
  // 90 deg. Held in W, the integral still asks for acceleration along +x_W, which at heading
  // 90 deg is to the vehicle's right: roll right (d_lat up), no pitch. A heading-frame integral
  // would ask for "forward" at either heading and give the same servo commands at both.
  Fixture f;
  AdaptationStage ad(params(), gains(), f.ff);
  VelocityCommand c;
  c.v_world_m_s = Eigen::Vector3d(1.0, 0, 0);
  const Outputs y0 = f.hover_at(0.0), y90 = f.hover_at(90 * kDeg);
  for (int i = 0; i < 2500; ++i) ad.update(c, y0);
  const std::vector<double> I = ad.to_vector();
  EXPECT_NEAR(I[0], 5.0, 1e-9);  // [I_x, I_y] in W
  EXPECT_NEAR(I[1], 0.0, 1e-9);
  AdaptationStage at0 = ad, at90 = ad;  // the same integrators, rate loops included
  const ServoInputs u0 = at0.update(VelocityCommand{}, y0);
  const ServoInputs u90 = at90.update(VelocityCommand{}, y90);
  // Kvi * 5 m = 0.5 m/s^2 -> 2.9 deg of attitude -> Kpp / Kpq * Kphi / Ktheta * 0.051 rad ~ 4e-3 rad
  std::printf("integral 5 m along +x_W: heading 0: d_lat %.5f d_lon %.5f; heading 90 deg: d_lat %.5f d_lon %.5f rad\n",
              u0.d_lat_rad, u0.d_lon_rad, u90.d_lat_rad, u90.d_lon_rad);
  EXPECT_GT(u90.d_lat_rad - u0.d_lat_rad, 2e-3);  // heading 90: roll right (towards +x_W); heading 0: none
  EXPECT_GT(u90.d_lon_rad - u0.d_lon_rad, 2e-3);  // heading 0: nose down (d_lon < 0); heading 90: none
  // A heading change alone leaves the stored integral unchanged (it is a world vector).
  EXPECT_NEAR(at90.to_vector()[0], I[0], 1e-9);
  EXPECT_NEAR(at90.to_vector()[1], I[1], 1e-9);
}

TEST(HeliAdaptation, AntiWindupFreezesOnlyTheSaturatedHeadingAxis) {
  // At heading 45 deg, a 10 m/s forward command clamps a_f from the first sample while a
  // 0.5 m/s lateral command does not clamp a_l. The integral is held in W, but the freeze acts
  // on its heading-frame component along the clamped axis: the forward component stays 0, the
  // left one integrates 0.5 m/s * t, and both world components move.
  Fixture f;
  const double psi = 45 * kDeg;
  const Outputs y = f.hover_at(psi);
  AdaptationStage ad(params(), gains(), f.ff);
  VelocityCommand c;
  const Eigen::Vector2d fwd(std::cos(psi), std::sin(psi)), left(-std::sin(psi), std::cos(psi));
  c.v_world_m_s << 10.0 * fwd + 0.5 * left, 0.0;
  for (int i = 0; i < 5000; ++i) ad.update(c, y);  // 10 s, measurements held
  const std::vector<double> I = ad.to_vector();
  const Eigen::Vector2d Iw(I[0], I[1]);
  std::printf("45 deg, forward clamped: I_W [%.6f, %.6f] m, forward component %.3e m, left component %.6f m\n", Iw.x(), Iw.y(),
              fwd.dot(Iw), left.dot(Iw));
  EXPECT_NEAR(fwd.dot(Iw), 0.0, 1e-9);
  EXPECT_NEAR(left.dot(Iw), 0.5 * 10.0, 1e-6);
  EXPECT_LT(Iw.x(), -3.0);  // -sin(45 deg) * 5 m
  EXPECT_GT(Iw.y(), 3.0);   //  cos(45 deg) * 5 m
}

namespace {
/// The shipped gains with the pure load-force feed-forward of README "Load-force feed-forward" only: the attitude
/// corrections, the command feed-forward and the disturbance observer (README "Flight fidelity") off.
AdaptationGains load_ff_gains(bool enabled, double gain, double tau_s) {
  AdaptationGains g = gains();
  g.load_ff_tilt_uses_load = false;
  g.load_ff_flap_correction = false;
  g.cmd_ff_enabled = false;
  g.dob_enabled = false;
  g.load_ff_enabled = enabled;
  g.load_ff_gain = gain;
  g.load_ff_filter_time_constant_s = tau_s;
  return g;
}
}  // namespace

TEST(HeliAdaptation, LoadForceFeedforwardChannels) {
  // Unfiltered feed-forward, one sample at the hover trim (zero errors, integrators at 0): the
  // measured load force F (world, on the vehicle) adds a = -gain F / m. Its vertical part goes
  // through the collective law (and k_ct, k_cr), its horizontal part, rotated into the heading
  // frame, through theta_d = -atan(a_f / g), phi_d = atan(-a_l / g) + phi_0 and the P paths.
  Fixture f;
  const AdaptationGains& g = gains();
  const double m = params().m_kg, G = f.ff.g_m_s2;
  for (double psi : {0.0, 90 * kDeg, -135 * kDeg}) {
    const Outputs y = f.hover_at(psi);
    auto first = [&](const AdaptationGains& k, const Eigen::Vector3d& F) {
      Outputs yf = y;
      yf.load_force_world_n = F;
      AdaptationStage ad(params(), k, f.ff);
      return ad.update(VelocityCommand{}, yf);
    };
    const AdaptationGains on = load_ff_gains(true, 1.0, 0.0), half = load_ff_gains(true, 0.5, 0.0);
    const ServoInputs base = first(on, Eigen::Vector3d::Zero());
    // disabled: the measured force is ignored
    const ServoInputs off = first(load_ff_gains(false, 1.0, 0.0), Eigen::Vector3d(3, -2, -19.6));
    EXPECT_EQ(off.d_col_rad, base.d_col_rad);
    EXPECT_EQ(off.d_lat_rad, base.d_lat_rad);
    EXPECT_EQ(off.d_lon_rad, base.d_lon_rad);
    // vertical: a 2 kg load's weight
    const Eigen::Vector3d Fz(0, 0, -2.0 * G);
    const ServoInputs up = first(on, Fz);
    const double dcol = (2.0 * G / m) / (g.Z_col_m_s2_rad * std::cos(y.phi_rad) * std::cos(y.theta_rad));
    EXPECT_NEAR(up.d_col_rad - base.d_col_rad, dcol, 1e-12) << psi;
    EXPECT_NEAR(up.d_t - base.d_t, g.k_ct_1_rad * dcol, 1e-12) << psi;
    EXPECT_NEAR(up.d_r_cmd_rad - base.d_r_cmd_rad, g.k_cr * dcol, 1e-12) << psi;
    EXPECT_NEAR(up.d_lat_rad, base.d_lat_rad, 1e-12) << psi;
    EXPECT_NEAR(up.d_lon_rad, base.d_lon_rad, 1e-12) << psi;
    EXPECT_NEAR(first(half, Fz).d_col_rad - base.d_col_rad, 0.5 * dcol, 1e-12) << psi;
    // horizontal: a 3 N pull along -y_W asks for 3 N / m along +y_W
    const ServoInputs pull = first(on, Eigen::Vector3d(0, -3.0, 0));
    const double a = 3.0 / m, a_f = std::sin(psi) * a, a_l = std::cos(psi) * a;
    EXPECT_NEAR(pull.d_lon_rad - base.d_lon_rad, g.Kpq * g.Ktheta_1_s * -std::atan(a_f / G), 1e-12) << psi;
    EXPECT_NEAR(pull.d_lat_rad - base.d_lat_rad, g.Kpp * g.Kphi_1_s * std::atan(-a_l / G), 1e-12) << psi;
    EXPECT_NEAR(pull.d_col_rad, base.d_col_rad, 1e-12) << psi;
    if (psi == 0.0) {
      EXPECT_LT(pull.d_lat_rad, base.d_lat_rad - 1e-3);  // towards +y_W = left: roll left
    }
  }
}

TEST(HeliAdaptation, LoadForceFilterStateIsDigestedAndReset) {
  // First-order low-pass, exact at the controller period: after n samples of a constant force
  // the filtered force is F (1 - exp(-n dt / tau)). It is entries 8-10 of to_vector(), reset()
  // zeroes it, it runs in landed mode (without acting), and it is never touched while disabled.
  Fixture f;
  const double tau = 0.2, dt = gains().controller_period_s;
  const Eigen::Vector3d F(2.0, -3.0, -10.0);
  Outputs y = f.hover_at(0.3);
  y.load_force_world_n = F;
  AdaptationStage ad(params(), load_ff_gains(true, 1.0, tau), f.ff);
  AdaptationStage unfiltered(params(), load_ff_gains(true, 1.0, 0.0), f.ff);
  const ServoInputs u1 = ad.update(VelocityCommand{}, y), u1_raw = unfiltered.update(VelocityCommand{}, y);
  AdaptationStage none(params(), load_ff_gains(true, 1.0, 0.0), f.ff);
  Outputs y0 = y;
  y0.load_force_world_n.setZero();
  const ServoInputs u1_none = none.update(VelocityCommand{}, y0);
  // one sample: the collective moves by the filter's first step, alpha = 1 - exp(-dt / tau), of the raw one
  EXPECT_NEAR((u1.d_col_rad - u1_none.d_col_rad) / (u1_raw.d_col_rad - u1_none.d_col_rad), -std::expm1(-dt / tau), 1e-9);
  for (int n = 2; n <= 100; ++n) ad.update(VelocityCommand{}, y);
  const std::vector<double> v = ad.to_vector();
  ASSERT_EQ(v.size(), 22u);
  const double frac = -std::expm1(-100 * dt / tau);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(v[8 + i], F[i] * frac, 1e-12 * F.norm()) << i;
    EXPECT_EQ(v[8 + i], ad.filtered_load_force_world_n()[i]);
  }
  ad.reset();
  for (double x : ad.to_vector()) EXPECT_EQ(x, 0.0);
  // landed: the filter runs, the parked outputs do not change
  const Outputs ground = world_outputs(params(), initial_state_on_ground(params(), f.env, 0, 0, 0).state, F);
  ASSERT_TRUE(ground.weight_on_skids);
  const ServoInputs parked = ad.update(VelocityCommand{}, ground);
  EXPECT_TRUE(ad.landed());
  EXPECT_EQ(parked.d_col_rad, gains().d_col_landed_rad);
  EXPECT_EQ(parked.d_lat_rad, 0.0);
  EXPECT_EQ(parked.d_lon_rad, 0.0);
  EXPECT_NEAR(ad.to_vector()[10], F.z() * -std::expm1(-dt / tau), 1e-12);
  // disabled: the filter state stays zero under a load
  AdaptationStage off(params(), load_ff_gains(false, 1.0, tau), f.ff);
  for (int n = 0; n < 10; ++n) off.update(VelocityCommand{}, y);
  for (int i = 8; i < 11; ++i) EXPECT_EQ(off.to_vector()[i], 0.0);
}

TEST(HeliAdaptation, LoadAttitudeCorrectionsChannels) {
  // README "Flight fidelity", one unfiltered sample at the hover trim: with the load feed-forward's two
  // attitude corrections the attitude targets move from theta_d = -atan(a_f / g),
  // phi_d = atan(-a_l / g) + phi_0 to the ones with the vertical specific force the rotor carries,
  // g - F_z / m, and the flapping that balances the joint force's moment about the CG:
  // theta_d += l F_x / hub, phi_d -= l F_y / hub (FRD body axes, hub = K_beta + m g_tilt h_mr).
  // The attitude P then passes the change through Kpq Ktheta and Kpp Kphi (rates at trim are 0).
  Fixture f;
  const double m = params().m_kg, G = f.ff.g_m_s2, l = params().l_joint_m;
  for (double psi : {0.0, 60 * kDeg}) {
    Outputs y = f.hover_at(psi);
    y.load_force_world_n = Eigen::Vector3d(-4.0, 2.5, -9.0);  // back, to the left, down
    AdaptationGains plain = load_ff_gains(true, 1.0, 0.0), corrected = plain;
    corrected.load_ff_tilt_uses_load = corrected.load_ff_flap_correction = true;
    const ServoInputs u0 = AdaptationStage(params(), plain, f.ff).update(VelocityCommand{}, y);
    const ServoInputs u1 = AdaptationStage(params(), corrected, f.ff).update(VelocityCommand{}, y);
    const Eigen::Vector3d a = -y.load_force_world_n / m;
    const double c = std::cos(y.psi_rad), s = std::sin(y.psi_rad);
    const double a_f = c * a.x() + s * a.y(), a_l = -s * a.x() + c * a.y();
    const double g_tilt = G - y.load_force_world_n.z() / m, hub = params().K_beta_N_m_rad + m * g_tilt * params().h_mr_m;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(y.q_world_body[0], y.q_world_body[1], y.q_world_body[2], y.q_world_body[3]).toRotationMatrix();
    const Eigen::Vector3d F_flu = R.transpose() * y.load_force_world_n;
    const double dtheta = (-std::atan(a_f / g_tilt) + l * F_flu.x() / hub) - (-std::atan(a_f / G));
    const double dphi = (std::atan(-a_l / g_tilt) + l * F_flu.y() / hub) - std::atan(-a_l / G);  // F_y,FRD = -F_y,FLU
    EXPECT_NEAR(u1.d_lon_rad - u0.d_lon_rad, gains().Kpq * gains().Ktheta_1_s * dtheta, 1e-12) << psi;
    EXPECT_NEAR(u1.d_lat_rad - u0.d_lat_rad, gains().Kpp * gains().Kphi_1_s * dphi, 1e-12) << psi;
    EXPECT_EQ(u1.d_col_rad, u0.d_col_rad) << psi;  // the collective law is unchanged
    EXPECT_GT(std::fabs(dtheta) + std::fabs(dphi), 1e-3) << psi;  // and the corrections are not negligible here
  }
}
