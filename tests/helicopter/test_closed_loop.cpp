// Closed-loop tests of the adaptation stage on the core model (helicopter-model.md Section 8.6
// and the list): hover hold, forward / lateral / climb / yaw-rate steps, take-off from
// the skids, hover with a 1 kg load on the hook spring in 5.5 m/s crosswind, 60 s of gentle
// manoeuvres, the governor step (T12), the step-size check of Section 5 and determinism.
// The adaptation stage runs every second 1 ms step, decided by integer step parity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "heli_test_util.hpp"

using namespace heli_test;

namespace {

/// 90 % rise time of a step 0 -> target (first crossing), overshoot [%], and final value.
struct StepMetrics {
  double t90 = -1, overshoot_pct = 0, final_value = 0;
};
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& v, double target) {
  StepMetrics m;
  double peak = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (m.t90 < 0 && v[i] / target >= 0.9) m.t90 = t[i];
    peak = std::max(peak, v[i] / target);
  }
  m.overshoot_pct = std::max(0.0, (peak - 1.0) * 100.0);
  m.final_value = v.back();
  return m;
}

/// Standard deviation of x minus its centred 1 s moving average (sampled every ms): the
/// oscillatory part of a signal, insensitive to a slow integral tail.
double oscillation_rms(const std::vector<double>& x, std::size_t from) {
  const std::size_t w = 500;
  double acc = 0;
  int n = 0;
  for (std::size_t i = from + w; i + w < x.size(); ++i) {
    double mean = 0;
    for (std::size_t j = i - w; j <= i + w; ++j) mean += x[j];
    mean /= static_cast<double>(2 * w + 1);
    acc += (x[i] - mean) * (x[i] - mean);
    ++n;
  }
  return n ? std::sqrt(acc / n) : 0.0;
}

struct Rotated {
  double forward, left;
};
Rotated heading_frame(const Eigen::Vector3d& v, double psi) {
  return {std::cos(psi) * v.x() + std::sin(psi) * v.y(), -std::sin(psi) * v.x() + std::cos(psi) * v.y()};
}

/// Rounded Section 7.3 hover values as a controller configured from the spec's table would use.
Feedforward ff_table73() {
  Feedforward f;
  f.d_col0_rad = 0.10452;
  f.d_lat0_rad = 0.00191;
  f.d_lon0_rad = 0.0;
  f.d_r0_rad = 0.0848;
  f.d_t0 = 0.5566;
  f.phi0_rad = 4.77 * kDeg;
  f.g_m_s2 = 9.7917;
  return f;
}

/// Forward step run from the sea-level hover trim at heading psi: returns world velocity history.
struct Trace {
  std::vector<double> t;
  std::vector<Outputs> y;
  std::vector<ServoInputs> u;
};
Trace velocity_step(const Eigen::Vector3d& v_cmd_heading, double psi_dot_cmd, double psi_world, double T_s,
                  const Environment& env) {
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), psi_world);
  ClosedLoop cl(env, ic, ff_hover(env));
  VelocityCommand cmd;
  const double c = std::cos(psi_world), s = std::sin(psi_world);
  cmd.v_world_m_s = Eigen::Vector3d(c * v_cmd_heading.x() - s * v_cmd_heading.y(), s * v_cmd_heading.x() + c * v_cmd_heading.y(),
                                    v_cmd_heading.z());
  cmd.psi_dot_rad_s = psi_dot_cmd;
  Trace r;
  const int64_t n = static_cast<int64_t>(T_s * 1000.0 + 0.5);
  for (int64_t k = 0; k <= n; ++k) {
    r.t.push_back(cl.t());
    r.y.push_back(cl.advance(cmd));
    r.u.push_back(cl.u);
  }
  return r;
}
}  // namespace

// ------------------------------------------------------------------------------------------
TEST(HeliClosedLoop, HoverHoldZeroCommand30sCalm) {
  const Environment env = project_env();
  const double psi = 30 * kDeg;
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 20), psi);
  ClosedLoop cl(env, ic, ff_table73());
  const Eigen::Vector3d p0 = cl.outputs().p_world_m;
  double drift = 0, vmax = 0, wmax = 0, dOmega = 0;
  for (int k = 0; k < 30000; ++k) {
    const Outputs y = cl.advance(VelocityCommand{});
    drift = std::max(drift, (y.p_world_m - p0).norm());
    vmax = std::max(vmax, y.v_world_m_s.norm());
    wmax = std::max(wmax, y.omega_body_rad_s.norm());
    dOmega = std::max(dOmega, std::fabs(y.rotor_speed_rad_s - 167.0));
  }
  std::printf("hover hold 30 s: max drift %.4f m, max |v| %.5f m/s, max |omega| %.5f rad/s, max |Omega-167| %.4f rad/s\n",
              drift, vmax, wmax, dOmega);
  EXPECT_LT(drift, 0.1);
  EXPECT_LT(vmax, 0.02);
  EXPECT_LT(wmax, 0.02);
  EXPECT_LT(dOmega, 0.1);
  EXPECT_NEAR(cl.outputs().psi_rad, psi, 1e-3);
}

TEST(HeliClosedLoop, ForwardStep2msRiseTimeAndNoSustainedOscillation) {
  const Environment env = sea_level();
  const Trace r = velocity_step(Eigen::Vector3d(2, 0, 0), 0, 0.0, 15.0, env);
  std::vector<double> vx, vy, vz, qrate;
  for (const Outputs& y : r.y) {
    vx.push_back(y.v_world_m_s.x());
    vy.push_back(y.v_world_m_s.y());
    vz.push_back(y.v_world_m_s.z());
    qrate.push_back(y.omega_body_rad_s.y());
  }
  const StepMetrics m = step_metrics(r.t, vx, 2.0);
  std::printf("forward step 0 -> 2 m/s (sea level, from hover trim):\n   t [s]   v_fwd [m/s]  v_lat [m/s]  v_up [m/s]  theta_FLU [deg]\n");
  for (double ts : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0}) {
    const std::size_t i = static_cast<std::size_t>(ts * 1000 + 0.5);
    std::printf("  %6.2f   %9.4f   %10.5f  %10.5f  %8.3f\n", r.t[i], vx[i], vy[i], vz[i], r.y[i].theta_rad / kDeg);
  }
  double vy_max = 0, vz_max = 0;
  for (std::size_t i = 0; i < vx.size(); ++i) {
    vy_max = std::max(vy_max, std::fabs(vy[i]));
    vz_max = std::max(vz_max, std::fabs(vz[i]));
  }
  const double osc_v = oscillation_rms(vx, 8000), osc_q = oscillation_rms(qrate, 8000);
  std::printf("  90%% rise %.3f s (spec 2.0 s), overshoot %.2f %% (spec 7.4 %%), v(15 s) %.4f, max |v_lat| %.4f, max |v_up| %.4f,"
              " oscillation rms after 8 s: v %.2e m/s, q %.2e rad/s\n",
              m.t90, m.overshoot_pct, m.final_value, vy_max, vz_max, osc_v, osc_q);
  EXPECT_GT(m.t90, 1.0);  // spec 2.0 s +/- 50 %
  EXPECT_LT(m.t90, 3.0);
  EXPECT_LT(m.overshoot_pct, 15.0);
  EXPECT_NEAR(m.final_value, 2.0, 0.1);
  EXPECT_LT(vy_max, 0.01);
  EXPECT_LT(vz_max, 0.1);
  EXPECT_LT(osc_v, 2e-3);
  EXPECT_LT(osc_q, 2e-3);
}

TEST(HeliClosedLoop, CommandsAreRotatedIntoTheHeadingFrame) {
  // The same forward step at heading 0 and at heading 100 deg (world command rotated) gives the
  // same heading-frame response.
  const Environment env = project_env();
  const double psi = 100 * kDeg;
  const Trace a = velocity_step(Eigen::Vector3d(2, 0.5, 0), 0, 0.0, 4.0, env);
  const Trace b = velocity_step(Eigen::Vector3d(2, 0.5, 0), 0, psi, 4.0, env);
  double worst = 0;
  for (std::size_t i = 0; i < a.y.size(); ++i) {
    const Rotated ra = heading_frame(a.y[i].v_world_m_s, 0.0), rb = heading_frame(b.y[i].v_world_m_s, psi);
    worst = std::max({worst, std::fabs(ra.forward - rb.forward), std::fabs(ra.left - rb.left)});
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(heading_frame(b.y.back().v_world_m_s, psi).forward, heading_frame(a.y.back().v_world_m_s, 0).forward, 1e-6);
  EXPECT_GT(heading_frame(b.y.back().v_world_m_s, psi).forward, 1.8);
  EXPECT_GT(heading_frame(b.y.back().v_world_m_s, psi).left, 0.4);
  // In W the velocity points along the rotated command.
  EXPECT_LT(b.y.back().v_world_m_s.x(), 0.0);  // cos(100 deg) * 2 - sin(100 deg) * 0.5 < 0
}

TEST(HeliClosedLoop, LateralAndClimbStepsFromHover) {
  const Environment env = sea_level();
  {
    const Trace r = velocity_step(Eigen::Vector3d(0, 2, 0), 0, 0.0, 8.0, env);  // to the left (+y_W)
    std::vector<double> v;
    for (const Outputs& y : r.y) v.push_back(y.v_world_m_s.y());
    const StepMetrics m = step_metrics(r.t, v, 2.0);
    std::printf("lateral step 0 -> 2 m/s: 90%% rise %.3f s (spec 2.1), overshoot %.2f %% (spec 3.6), v(8 s) %.4f\n", m.t90,
                m.overshoot_pct, m.final_value);
    EXPECT_GT(m.t90, 1.05);
    EXPECT_LT(m.t90, 3.15);
    EXPECT_LT(m.overshoot_pct, 15.0);
    EXPECT_NEAR(m.final_value, 2.0, 0.1);
  }
  {
    const Trace r = velocity_step(Eigen::Vector3d(0, 0, 1), 0, 0.0, 6.0, env);
    std::vector<double> v;
    for (const Outputs& y : r.y) v.push_back(y.v_world_m_s.z());
    const StepMetrics m = step_metrics(r.t, v, 1.0);
    std::printf("climb step 0 -> 1 m/s: 90%% rise %.3f s (spec 2.0), overshoot %.2f %% (spec 0), v(6 s) %.4f\n", m.t90,
                m.overshoot_pct, m.final_value);
    EXPECT_GT(m.t90, 1.0);
    EXPECT_LT(m.t90, 3.0);
    EXPECT_LT(m.overshoot_pct, 5.0);
    EXPECT_NEAR(m.final_value, 1.0, 0.03);
  }
}

TEST(HeliClosedLoop, YawRateStep) {
  const Environment env = sea_level();
  const Trace r = velocity_step(Eigen::Vector3d::Zero(), 0.5, 0.0, 3.0, env);
  std::vector<double> psi_dot;
  double dOmega = 0;
  for (const Outputs& y : r.y) {
    // world yaw rate from the FLU body rates: psi_dot = (q' sin phi + r' cos phi) / cos theta
    psi_dot.push_back((y.omega_body_rad_s.y() * std::sin(y.phi_rad) + y.omega_body_rad_s.z() * std::cos(y.phi_rad)) /
                      std::cos(y.theta_rad));
    dOmega = std::max(dOmega, std::fabs(y.rotor_speed_rad_s - 167.0));
  }
  const StepMetrics m = step_metrics(r.t, psi_dot, 0.5);
  std::printf("yaw-rate step 0 -> 0.5 rad/s (W, CCW): 90%% rise %.3f s (spec 0.13), overshoot %.2f %% (spec 7), max |Omega-167| %.3f rad/s\n",
              m.t90, m.overshoot_pct, dOmega);
  EXPECT_GT(m.t90, 0.065);
  EXPECT_LT(m.t90, 0.2);
  EXPECT_LT(m.overshoot_pct, 15.0);
  EXPECT_NEAR(m.final_value, 0.5, 0.02);
  EXPECT_LT(dOmega, 0.5);
  EXPECT_GT(r.y.back().psi_rad, 1.0);  // CCW seen from above: the world heading grows
}

TEST(HeliClosedLoop, Section86DisturbanceRampAndWindRows) {
  const Environment env = sea_level();
  {
    // disturbance [1, -1, 0.5] m/s (W) and [0.3, -0.3, 0.2] rad/s (FRD body) on the hover trim
    InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
    const Eigen::Matrix3d R = rotation_from_quat(ic.state.quat_ned_frd());
    ic.state.x.segment<3>(kVb) = R.transpose() * flip_yz(Eigen::Vector3d(1, -1, 0.5));
    ic.state.x.segment<3>(kWb) = Eigen::Vector3d(0.3, -0.3, 0.2);
    ClosedLoop cl(env, ic, ff_hover(env));
    double v_after4 = 0;
    for (int k = 0; k < 10000; ++k) {
      const Outputs y = cl.advance(VelocityCommand{});
      if (k >= 4000) v_after4 = std::max(v_after4, y.v_world_m_s.norm());
    }
    std::printf("disturbance [1,-1,0.5] m/s, [0.3,-0.3,0.2] rad/s: max |v| from 4 s to 10 s %.4f m/s (spec: within 0.15 in 4 s)\n",
                v_after4);
    EXPECT_LT(v_after4, 0.15);
  }
  {
    // ramp to 10 m/s forward in 10 s, hold 15 s: the pitch matches the 7.2 trim (-4.1 deg)
    const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
    ClosedLoop cl(env, ic, ff_hover(env));
    VelocityCommand c;
    for (int k = 0; k < 25000; ++k) {
      c.v_world_m_s.x() = std::min(10.0, k * 1e-3);
      cl.advance(c);
    }
    const Outputs y = cl.outputs();
    std::printf("ramp to 10 m/s: v %.4f m/s, theta (FRD) %.3f deg (7.2 trim -4.10)\n", y.v_world_m_s.x(), -y.theta_rad / kDeg);
    EXPECT_NEAR(y.v_world_m_s.x(), 10.0, 0.2);  // slow integral tail after a ramp (8.6: "slow integral tail")
    EXPECT_NEAR(-y.theta_rad / kDeg, -4.10, 0.1);
  }
  {
    // 3 m/s wind applied at t = 0 on a calm-air hover trim: position drift < 1.5 m, recovers
    const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
    Environment windy = env;
    windy.wind_world_m_s = Eigen::Vector3d(3, 0, 0);
    ClosedLoop cl(windy, ic, ff_hover(env));
    const Eigen::Vector3d p0 = cl.outputs().p_world_m;
    double drift = 0;
    for (int k = 0; k < 30000; ++k) drift = std::max(drift, (cl.advance(VelocityCommand{}).p_world_m - p0).norm());
    std::printf("3 m/s wind at t = 0: max drift %.3f m (spec < 1.5 m), |v| at 30 s %.4f m/s\n", drift, cl.outputs().v_world_m_s.norm());
    EXPECT_LT(drift, 1.5);
    EXPECT_LT(cl.outputs().v_world_m_s.norm(), 0.02);
  }
}

// ------------------------------------------------------------------------------------------
TEST(HeliClosedLoop, ClimbAt1msFromTheGround) {
  // Parked on the skids, rotor idling, zero command for 3 s (must stay parked), then 1 m/s climb.
  const Environment env = project_env();
  const InitialCondition ic = initial_state_on_ground(params(), env, 1.0, 2.0, 0.3);
  ClosedLoop cl(env, ic, ff_hover(env));
  const Eigen::Vector3d p0 = cl.outputs().p_world_m;
  double parked_motion = 0;
  for (int k = 0; k < 3000; ++k) {
    const Outputs y = cl.advance(VelocityCommand{});
    parked_motion = std::max(parked_motion, (y.p_world_m - p0).norm());
    ASSERT_TRUE(y.weight_on_skids) << "left the ground under a zero command at step " << k;
  }
  EXPECT_TRUE(cl.ad.landed());
  EXPECT_LT(parked_motion, 2e-3);
  VelocityCommand climb;
  climb.v_world_m_s = Eigen::Vector3d(0, 0, 1.0);
  double t_liftoff = -1, t90 = -1, tilt_max = 0, min_vz_after_liftoff = 1e9, dOmega = 0;
  bool touched_again = false;
  for (int k = 0; k < 8000; ++k) {
    const Outputs y = cl.advance(climb);
    dOmega = std::max(dOmega, std::fabs(y.rotor_speed_rad_s - 167.0));
    const double t = k * 1e-3;
    if (t_liftoff < 0 && !y.weight_on_skids) t_liftoff = t;
    if (t_liftoff >= 0 && y.weight_on_skids) touched_again = true;
    if (t_liftoff >= 0 && t > t_liftoff + 0.2) min_vz_after_liftoff = std::min(min_vz_after_liftoff, y.v_world_m_s.z());
    if (t90 < 0 && y.v_world_m_s.z() >= 0.9) t90 = t;
    tilt_max = std::max(tilt_max, std::fabs(y.theta_rad) + std::fabs(y.phi_rad - 4.77 * kDeg));
  }
  const Outputs y = cl.outputs();
  const double horiz = (y.p_world_m - p0).head<2>().norm();
  std::printf("climb from the ground: parked 3 s (max motion %.2e m), lift-off %.3f s after the climb command, 90%% of 1 m/s at %.3f s,"
              " v_up(8 s) %.4f, height %.3f m, horizontal drift %.3f m, max tilt from trim %.2f deg, heading change %.4f rad, max |Omega-167| %.3f rad/s\n",
              parked_motion, t_liftoff, t90, y.v_world_m_s.z(), y.p_world_m.z(), horiz, tilt_max / kDeg, y.psi_rad - 0.3, dOmega);
  EXPECT_GE(t_liftoff, 0.0);
  EXPECT_LT(t_liftoff, 1.0);
  EXPECT_FALSE(touched_again);
  EXPECT_GT(t90, 1.0);  // spec climb step: 90 % at 2.0 s (+/- 50 %)
  EXPECT_LT(t90, 3.0);
  EXPECT_GT(min_vz_after_liftoff, 0.0);
  EXPECT_NEAR(y.v_world_m_s.z(), 1.0, 0.03);
  EXPECT_GT(y.p_world_m.z(), 6.0);
  EXPECT_LT(horiz, 0.5);
  EXPECT_LT(tilt_max, 10 * kDeg);
  EXPECT_LT(dOmega, 3.0);  // the governor holds the rotor through the take-off (measured ~2.1 rad/s)
  // The yaw loop is PI on the rate: it holds the heading with the stiffness Kir, so the changed
  // tail pitch of the climb leaves an offset of delta_d_r / Kir (a few hundredths of a rad).
  EXPECT_NEAR(y.psi_rad, 0.3, 0.05);
}

TEST(HeliClosedLoop, DescendsAndStaysLanded) {
  // From a 1.5 m hover, descend at 0.5 m/s; on touch-down the stage goes to landed mode.
  const Environment env = project_env();
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 1.5), 0.0);
  ClosedLoop cl(env, ic, ff_hover(env));
  VelocityCommand down;
  down.v_world_m_s = Eigen::Vector3d(0, 0, -0.5);
  double t_touch = -1;
  for (int k = 0; k < 8000; ++k) {
    const Outputs y = cl.advance(down);
    if (t_touch < 0 && y.weight_on_skids) t_touch = k * 1e-3;
  }
  const Eigen::Vector3d p_land = cl.outputs().p_world_m;
  for (int k = 0; k < 3000; ++k) cl.advance(down);
  const Outputs y = cl.outputs();
  std::printf("descent and landing: touch-down at %.3f s, rest height %.4f m, motion in the last 3 s %.2e m\n", t_touch,
              y.p_world_m.z(), (y.p_world_m - p_land).norm());
  EXPECT_GT(t_touch, 1.5);
  EXPECT_LT(t_touch, 5.0);
  EXPECT_TRUE(cl.ad.landed());
  EXPECT_TRUE(y.weight_on_skids);
  EXPECT_NEAR(y.p_world_m.z(), 0.25, 0.01);
  EXPECT_LT((y.p_world_m - p_land).norm(), 1e-3);
  EXPECT_LT(y.v_world_m_s.norm(), 1e-3);
}

// ------------------------------------------------------------------------------------------
namespace {
/// Hover (zero command) with a 1 kg point-mass load on the hook spring in 5.5 m/s crosswind,
/// 40 s. The load is integrated here by RK4, coupled by exchanged states: at each step both
/// sides take the partner's state at t_k and extrapolate it inside their stages. The controller
/// knows neither the load nor the wind (trim of the unloaded vehicle in calm air).
struct HookLoadHoverResult {
  double drift = 0, vmax = 0, tilt = 0, rmax = 0, late_v = 0, tension = 0, static_tension = 0;
};
HookLoadHoverResult hook_load_hover(const AdaptationGains& gains_used) {
  const Environment calm = project_env();
  Environment env = calm;
  env.wind_world_m_s = Eigen::Vector3d(0, 5.5, 0);  // crosswind (heading 0: from the right side)
  const InitialCondition ic = initial_state_hover_trim(params(), calm, Eigen::Vector3d(0, 0, 20), 0.0);
  ClosedLoop cl(env, ic, ff_hover(calm), gains_used);
  const physics::SpringDamperParams spring{10000.0, 0.2, 0.1, false};
  const double m_load = 1.0, g = env.g_m_s2;
  const double cdA = 1.05 * 0.04;  // a 0.2 m cube, as the project's payload
  physics::PointState load;
  load.p_world_m = joint_state_world(params(), ic.state).p_world_m +
                   Eigen::Vector3d(0, 0, -(spring.rest_length_m + m_load * g / spring.k_n_m));
  physics::PointState joint_at_k;
  cl.hook_at = [&](int64_t, const State& s) {
    joint_at_k = joint_state_world(params(), s);
    return HookInput{true, load, spring};
  };
  auto load_acc = [&](const physics::PointState& l, double tau) {
    const physics::PointState jt = physics::extrapolate(joint_at_k, tau);
    const Eigen::Vector3d F_joint = physics::hook_force_on_joint(spring, jt, l);
    const Eigen::Vector3d v_rel = l.v_world_m_s - env.wind_world_m_s;
    const Eigen::Vector3d drag = -0.5 * env.rho_kg_m3 * cdA * v_rel.norm() * v_rel;
    return Eigen::Vector3d((-F_joint + drag) / m_load + Eigen::Vector3d(0, 0, -g));
  };
  HookLoadHoverResult r;
  const Eigen::Vector3d p0 = cl.outputs().p_world_m;
  double tension_sum = 0;
  int n_late = 0;
  const double dt = cl.dt;
  for (int k = 0; k < 40000; ++k) {
    const Outputs y = cl.advance(VelocityCommand{});  // uses `load` at t_k, sets joint_at_k
    const physics::PointState l0 = load;
    const Eigen::Vector3d k1v = load_acc(l0, 0), k1p = l0.v_world_m_s;
    const physics::PointState l1{l0.p_world_m + 0.5 * dt * k1p, l0.v_world_m_s + 0.5 * dt * k1v};
    const Eigen::Vector3d k2v = load_acc(l1, 0.5 * dt), k2p = l1.v_world_m_s;
    const physics::PointState l2{l0.p_world_m + 0.5 * dt * k2p, l0.v_world_m_s + 0.5 * dt * k2v};
    const Eigen::Vector3d k3v = load_acc(l2, 0.5 * dt), k3p = l2.v_world_m_s;
    const physics::PointState l3{l0.p_world_m + dt * k3p, l0.v_world_m_s + dt * k3v};
    const Eigen::Vector3d k4v = load_acc(l3, dt), k4p = l3.v_world_m_s;
    load.p_world_m = l0.p_world_m + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    load.v_world_m_s = l0.v_world_m_s + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    EXPECT_TRUE(y.p_world_m.allFinite() && load.p_world_m.allFinite()) << "k " << k;
    if (!(y.p_world_m.allFinite() && load.p_world_m.allFinite())) return r;
    r.drift = std::max(r.drift, (y.p_world_m - p0).norm());
    r.vmax = std::max(r.vmax, y.v_world_m_s.norm());
    r.tilt = std::max(r.tilt, std::max(std::fabs(y.phi_rad), std::fabs(y.theta_rad)));
    r.rmax = std::max(r.rmax, (y.joint_p_world_m - load.p_world_m).norm());
    if (k >= 30000) {
      r.late_v = std::max(r.late_v, y.v_world_m_s.norm());
      tension_sum += cl.last_load.norm();
      ++n_late;
    }
  }
  r.tension = tension_sum / n_late;
  const double drag_ss = 0.5 * env.rho_kg_m3 * cdA * 5.5 * 5.5;
  r.static_tension = std::hypot(m_load * g, drag_ss);
  return r;
}
}  // namespace

TEST(HeliClosedLoop, HoverWith1kgLoadOnHookSpringIn55msCrosswind) {
  // The same bounds with the load-force feed-forward off and on (shipped gain and filter): the
  // hook spring (10 kN/m, 1 kg: a bounce near 100 rad/s) puts fast content into the measured
  // force that the feed-forward passes on to the attitude loops.
  for (const bool ff_on : {false, true}) {
    const HookLoadHoverResult r = hook_load_hover(gains_with_load_ff(ff_on));
    const char* name = ff_on ? "on" : "off";
    std::printf("1 kg load on the hook spring, 5.5 m/s crosswind, 40 s, load feed-forward %s: max drift %.3f m, max |v| %.3f m/s,"
                " max tilt %.2f deg, max hook length %.4f m, max |v| in the last 10 s %.4f m/s, mean hook force there %.3f N"
                " (static %.3f N)\n",
                name, r.drift, r.vmax, r.tilt / kDeg, r.rmax, r.late_v, r.tension, r.static_tension);
    EXPECT_LT(r.drift, 6.0) << name;  // velocity loop only: no position hold here (the kinematic controller's job)
    EXPECT_LT(r.vmax, 2.0) << name;
    EXPECT_LT(r.tilt, 15 * kDeg) << name;
    EXPECT_LT(r.rmax, 0.105) << name;   // no runaway stretch of the 10 kN/m spring
    EXPECT_LT(r.late_v, 0.05) << name;  // settled, holding the hover
    EXPECT_NEAR(r.tension, r.static_tension, 0.05) << name;
  }
}

// ------------------------------------------------------------------------------------------
namespace {
/// Hover under a constant world yaw-rate command (zero translational command) with a steady
/// world-frame disturbance: wind, or a constant world-frame pull `pull_world_n` at the joint
/// (a hook spring to a "node" that rides along with the joint at a fixed world offset, so the
/// spring force is k * offset, like a cable to a distant payload). After `settle_s` it records,
/// over `window_s`, the horizontal ground speed, the excursion from p(settle_s) and the mean
/// horizontal velocity (net displacement / window: the drift rate).
struct YawingHoverResult {
  double heading_turned_rad = 0;     // unwrapped, whole run
  double max_speed_settled = 0;      // max horizontal ground speed in the window [m/s]
  double max_excursion_settled = 0;  // max horizontal distance from p(settle_s) in the window [m]
  double mean_speed_settled = 0;     // |p(end) - p(settle_s)| / window_s [m/s]
  double max_drift_total = 0;        // max horizontal distance from the start [m]
};
YawingHoverResult yawing_hover(const Eigen::Vector3d& wind_world, const Eigen::Vector3d& pull_world_n, double psi_dot,
                               double settle_s, double window_s) {
  const Environment calm = project_env();
  Environment env = calm;
  env.wind_world_m_s = wind_world;
  const InitialCondition ic = initial_state_hover_trim(params(), calm, Eigen::Vector3d(0, 0, 30), 0.0);
  ClosedLoop cl(env, ic, ff_hover(calm));  // the controller knows neither the wind nor the pull
  const physics::SpringDamperParams spring{1000.0, 0.0, 0.0, false};
  const Eigen::Vector3d offset = pull_world_n / spring.k_n_m;
  if (pull_world_n.squaredNorm() > 0) {
    cl.hook_at = [&](int64_t, const State& s) {
      physics::PointState node = joint_state_world(params(), s);
      node.p_world_m += offset;
      return HookInput{true, node, spring};
    };
  }
  VelocityCommand cmd;
  cmd.psi_dot_rad_s = psi_dot;
  YawingHoverResult r;
  const Eigen::Vector2d p0 = cl.outputs().p_world_m.head<2>();
  Eigen::Vector2d p_settle = p0, p = p0;
  double psi_prev = cl.outputs().psi_rad;
  const int64_t k_settle = static_cast<int64_t>(settle_s * 1000.0 + 0.5);
  const int64_t n = k_settle + static_cast<int64_t>(window_s * 1000.0 + 0.5);
  for (int64_t k = 0; k <= n; ++k) {
    const Outputs y = cl.advance(cmd);
    EXPECT_TRUE(y.p_world_m.allFinite()) << "k " << k;
    double dpsi = y.psi_rad - psi_prev;
    dpsi -= 2 * kPi * std::round(dpsi / (2 * kPi));
    r.heading_turned_rad += dpsi;
    psi_prev = y.psi_rad;
    p = y.p_world_m.head<2>();
    r.max_drift_total = std::max(r.max_drift_total, (p - p0).norm());
    if (k == k_settle) p_settle = p;
    if (k >= k_settle) {
      r.max_speed_settled = std::max(r.max_speed_settled, y.v_world_m_s.head<2>().norm());
      r.max_excursion_settled = std::max(r.max_excursion_settled, (p - p_settle).norm());
    }
  }
  r.mean_speed_settled = (p - p_settle).norm() / window_s;
  return r;
}
}  // namespace

TEST(HeliClosedLoop, YawingHoverRejectsWorldFixedWindAndPull) {
  // The disturbances of the formation flight (wind, the cable's pull) are fixed in W while the
  // helicopters yaw. Hover with a constant 0.3 rad/s yaw-rate command and a zero translational
  // command in 4 m/s wind along +x_W, and in calm air with a 3 N pull along -y_W: once the
  // integral has built up (30 s), the vehicle must stay put over the next two revolutions of
  // the heading. An integrator held in the heading frame cannot: the disturbance rotates at
  // -psi_dot in that frame, faster than the integral can follow, which leaves a steady
  // world-frame velocity error of about a_d / |Kv - j Kvi / psi_dot| (measured with that
  // integrator: mean drift 0.29-0.49 m/s, 12-20 m in the window). With the integral held in W
  // only the heading-dependent part of the aerodynamics is left (drag and fin forces change
  // with the relative wind direction), a bounded ripple at the yaw frequency.
  const double psi_dot = 0.3, settle = 30.0, window = 2 * (2 * kPi / psi_dot);
  const YawingHoverResult wind = yawing_hover(Eigen::Vector3d(4.0, 0, 0), Eigen::Vector3d::Zero(), psi_dot, settle, window);
  const YawingHoverResult pull = yawing_hover(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, -3.0, -5.0), psi_dot, settle, window);
  for (const auto& [name, r] : {std::pair{"4 m/s wind along +x_W", wind}, std::pair{"3 N pull along -y_W, 5 N down", pull}}) {
    std::printf("yawing hover 0.3 rad/s (%.1f rad turned), %s: in the %.1f s after %.0f s mean drift %.4f m/s, max speed %.4f m/s,"
                " max excursion %.4f m; max drift from the start %.3f m\n",
                r.heading_turned_rad, name, window, settle, r.mean_speed_settled, r.max_speed_settled, r.max_excursion_settled,
                r.max_drift_total);
    EXPECT_GT(r.heading_turned_rad, 0.95 * psi_dot * (settle + window)) << name;  // it did yaw, CCW
    EXPECT_LT(r.mean_speed_settled, 0.02) << name;
    EXPECT_LT(r.max_speed_settled, 0.25) << name;
    EXPECT_LT(r.max_excursion_settled, 1.0) << name;
  }
}

// ------------------------------------------------------------------------------------------
namespace {
/// Hover (zero command, heading 30 deg, calm air) with a constant world-frame force switched on
/// suddenly at the joint at t_on: a hook spring (no rest length, no damping) to a "node" that
/// rides along with the joint at the fixed world offset F / k, so the force is F throughout
/// (like the static pull of a cable). Records the excursion from the position at t_on.
struct SuddenForceResult {
  double max_horizontal_m = 0;  // max horizontal distance from p(t_on)
  double max_sink_m = 0;        // max of z(t_on) - z
  double max_rise_m = 0;        // max of z - z(t_on)
  double final_speed_m_s = 0;   // |v| at the end
  double max_tilt_change_rad = 0;  // max |phi - phi(t_on)| + |theta - theta(t_on)|
  Eigen::Vector2d final_disturbance_estimate = Eigen::Vector2d::Zero();  // the observer's, W, m/s^2
};
SuddenForceResult hover_under_sudden_force(const AdaptationGains& gains_used, const Eigen::Vector3d& force_world_n,
                                           double t_on_s, double T_s) {
  const Environment env = project_env();
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 30), 30 * kDeg);
  ClosedLoop cl(env, ic, ff_hover(env), gains_used);  // the trim knows nothing of the force
  const physics::SpringDamperParams spring{1000.0, 0.0, 0.0, false};
  const Eigen::Vector3d offset = force_world_n / spring.k_n_m;
  const int64_t k_on = static_cast<int64_t>(t_on_s * 1000.0 + 0.5);
  cl.hook_at = [&](int64_t k, const State& s) {
    if (k < k_on) return HookInput{};
    physics::PointState node = joint_state_world(params(), s);
    node.p_world_m += offset;
    return HookInput{true, node, spring};
  };
  SuddenForceResult r;
  Outputs y_on;
  const int64_t n = static_cast<int64_t>(T_s * 1000.0 + 0.5);
  for (int64_t k = 0; k < n; ++k) {
    const Outputs y = cl.advance(VelocityCommand{});
    EXPECT_TRUE(y.p_world_m.allFinite()) << "k " << k;
    if (!y.p_world_m.allFinite()) return r;
    if (k == k_on) y_on = y;
    if (k >= k_on) {
      const Eigen::Vector3d d = y.p_world_m - y_on.p_world_m;
      r.max_horizontal_m = std::max(r.max_horizontal_m, d.head<2>().norm());
      r.max_sink_m = std::max(r.max_sink_m, -d.z());
      r.max_rise_m = std::max(r.max_rise_m, d.z());
      r.max_tilt_change_rad =
          std::max(r.max_tilt_change_rad, std::fabs(y.phi_rad - y_on.phi_rad) + std::fabs(y.theta_rad - y_on.theta_rad));
    }
  }
  r.final_speed_m_s = cl.outputs().v_world_m_s.norm();
  r.final_disturbance_estimate = cl.ad.disturbance_estimate_world_m_s2();
  return r;
}
}  // namespace

TEST(HeliClosedLoop, LoadForceFeedforwardCutsTheDriftUnderASuddenLoad) {
  // Spec 8.6 row "2 kg load applied at t = 0" (its weight, 2 g N down, as a constant force), and
  // a 3 N horizontal pull along -y_W at heading 30 deg, each switched on at t = 1 s; 30 s.
  // Without the feed-forward only the PI velocity loops reject it (the integrals take ~10 s);
  // with it the measured force is cancelled after the filter's lag.
  const double g = project_env().g_m_s2;
  const std::pair<const char*, Eigen::Vector3d> cases[] = {{"2 kg load (19.58 N down)", Eigen::Vector3d(0, 0, -2.0 * g)},
                                                           {"3 N pull along -y_W", Eigen::Vector3d(0, -3.0, 0)}};
  for (const auto& [name, F] : cases) {
    const SuddenForceResult off = hover_under_sudden_force(gains_with_load_ff(false), F, 1.0, 31.0);
    const SuddenForceResult on = hover_under_sudden_force(gains_with_load_ff(true), F, 1.0, 31.0);
    for (const auto& [mode, r] : {std::pair{"off", off}, std::pair{"on ", on}}) {
      std::printf("sudden %s, feed-forward %s: max horizontal drift %.4f m, max sink %.4f m, max rise %.4f m,"
                  " max tilt change %.3f deg, |v| at 30 s %.5f m/s\n",
                  name, mode, r.max_horizontal_m, r.max_sink_m, r.max_rise_m, r.max_tilt_change_rad / kDeg, r.final_speed_m_s);
      EXPECT_LT(r.final_speed_m_s, 0.02) << name << ", " << mode;  // recovers (velocity loop: no position hold)
    }
    if (F.z() < 0) {
      // 2 kg load: the spec's 8.6 band (sink < 2.5 m) with and without; measured 2.470 m off,
      // 0.2003 m on (shipped gains of README "Flight fidelity": the observer acts on the horizontal only).
      EXPECT_LT(off.max_sink_m, 2.5) << name;
      EXPECT_LT(on.max_sink_m, 0.3) << name;
      EXPECT_LT(on.max_sink_m, 0.15 * off.max_sink_m) << name;
    } else {
      // 3 N pull: measured 0.183 m off, 0.049 m on with the shipped gains (the disturbance
      // observer rejects the unmeasured pull too); 4.435 m and 0.809 m with the pure PI of README "Load-force feed-forward".
      EXPECT_LT(on.max_horizontal_m, 1.2) << name;
      EXPECT_LT(on.max_horizontal_m, 0.3 * off.max_horizontal_m) << name;
    }
  }
}

TEST(HeliClosedLoop, DisturbanceObserverEstimatesAnUnmeasuredPull) {
  // README "Flight fidelity". The 3 N pull along -y_W of the test above, with the load feed-forward off so
  // that nothing measures it: the observer's estimate converges to what the pull costs the
  // loop, F / m times (1 + T l_joint / hub): the force itself, and the thrust lost to the flapping
  // (K_beta + T h_mr) b1 = l_joint F that balances its moment about the CG (the joint hangs
  // l_joint below it). The drift is a fraction of the one without the observer (PI alone).
  AdaptationGains with = gains_with_load_ff(false), without = with;
  without.dob_enabled = false;
  const Eigen::Vector3d F(0, -3.0, 0);
  const SuddenForceResult on = hover_under_sudden_force(with, F, 1.0, 21.0);
  const SuddenForceResult off = hover_under_sudden_force(without, F, 1.0, 21.0);
  const double T = params().m_kg * project_env().g_m_s2, hub = params().K_beta_N_m_rad + T * params().h_mr_m;
  const Eigen::Vector2d want = F.head<2>() / params().m_kg * (1.0 + T * params().l_joint_m / hub);
  std::printf("unmeasured 3 N pull: observer estimate [%.4f, %.4f] m/s^2 (predicted [%.4f, %.4f]); max drift %.3f m with, %.3f m without\n",
              on.final_disturbance_estimate.x(), on.final_disturbance_estimate.y(), want.x(), want.y(), on.max_horizontal_m,
              off.max_horizontal_m);
  EXPECT_LT((on.final_disturbance_estimate - want).norm(), 0.05 * want.norm());
  EXPECT_EQ(off.final_disturbance_estimate, Eigen::Vector2d::Zero());
  EXPECT_LT(on.max_horizontal_m, 0.3 * off.max_horizontal_m);
  EXPECT_LT(on.final_speed_m_s, 0.01);
}

TEST(HeliClosedLoop, CommandFeedforwardRemovesTheRampLag) {
  // README "Flight fidelity". A forward velocity ramp of 0.2 m/s^2 from hover (the order of the formation
  // commands' rates): P feedback alone lags it by a / Kv once the integral has not caught up;
  // the command's filtered rate fed forward removes most of that lag.
  const Environment env = project_env();
  auto lag_at_5s = [&](bool cmd_ff) {
    AdaptationGains g = gains();
    g.cmd_ff_enabled = cmd_ff;
    const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
    ClosedLoop cl(env, ic, ff_hover(env), g);
    VelocityCommand c;
    double e = 0;
    for (int k = 0; k <= 5000; ++k) {
      c.v_world_m_s.x() = 0.2 * k * 1e-3;
      e = c.v_world_m_s.x() - cl.advance(c).v_world_m_s.x();
    }
    return e;
  };
  const double off = lag_at_5s(false), on = lag_at_5s(true);
  std::printf("ramp 0.2 m/s^2: velocity lag at 5 s %.4f m/s without, %.4f m/s with the command feed-forward\n", off, on);
  EXPECT_GT(off, 0.1);  // ~ a / Kv = 0.22 m/s minus what the integral has caught up
  EXPECT_LT(std::fabs(on), 0.25 * off);
}

TEST(HeliClosedLoop, LoadForceFeedforwardIsInertWithoutALoad) {
  // No hook: the measured load force is exactly zero, so switching the feed-forward on must not
  // change a single bit of the spec 8.6 forward step (the acceptance tests run without a load).
  const Environment env = sea_level();
  auto run = [&](bool enabled) {
    const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.4);
    ClosedLoop cl(env, ic, ff_hover(env), gains_with_load_ff(enabled));
    VelocityCommand cmd;
    cmd.v_world_m_s = Eigen::Vector3d(2.0, -1.0, 0.5);
    cmd.psi_dot_rad_s = 0.3;
    for (int k = 0; k < 8000; ++k) cl.advance(cmd);
    return cl.full_state();
  };
  const std::vector<double> off = run(false), on = run(true);
  ASSERT_EQ(off.size(), on.size());
  EXPECT_EQ(std::memcmp(off.data(), on.data(), off.size() * sizeof(double)), 0);
}

// ------------------------------------------------------------------------------------------
TEST(HeliClosedLoop, SixtySecondsOfGentleManoeuvres) {
  const Params& P = params();
  const Environment env = project_env();
  const InitialCondition ic = initial_state_hover_trim(P, env, Eigen::Vector3d(0, 0, 30), 0.0);
  ClosedLoop cl(env, ic, ff_hover(env));
  VelocityCommand cmd;
  int64_t next_cmd_step = 0, j = 0;
  int saturated = 0, n = 0;
  double err2 = 0, err_max = 0, dOmega = 0, servo_excess = 0;
  for (int64_t k = 0; k < 60000; ++k) {
    if (k == next_cmd_step) {  // the 60 Hz kinematic command, held between updates
      const double t = k * 1e-3;
      cmd.v_world_m_s = Eigen::Vector3d(1.5 * std::sin(2 * kPi * t / 20), 1.0 * std::sin(2 * kPi * t / 15),
                                        0.5 * std::sin(2 * kPi * t / 12));
      cmd.psi_dot_rad_s = 0.3 * std::sin(2 * kPi * t / 10);
      ++j;
      next_cmd_step = (j * 1000) / 60;
    }
    const Outputs y = cl.advance(cmd);
    const ServoInputs& u = cl.u;
    ASSERT_TRUE(y.p_world_m.allFinite() && y.v_world_m_s.allFinite() && y.q_world_body.allFinite() &&
                std::isfinite(y.rotor_speed_rad_s))
        << "NaN at step " << k;
    ASSERT_TRUE(std::isfinite(u.d_col_rad) && std::isfinite(u.d_lat_rad) && std::isfinite(u.d_lon_rad) &&
                std::isfinite(u.d_r_cmd_rad) && std::isfinite(u.d_t));
    ASSERT_LE(std::fabs(u.d_col_rad), P.d_col_max_rad);
    ASSERT_LE(std::fabs(u.d_lat_rad), P.d_lat_max_rad);
    ASSERT_LE(std::fabs(u.d_lon_rad), P.d_lon_max_rad);
    ASSERT_LE(std::fabs(u.d_r_cmd_rad), P.d_r_cmd_max_rad);
    ASSERT_GE(u.d_t, 0.0);
    ASSERT_LE(u.d_t, 1.0);
    // actual deflections (servo outputs) stay in range too: gentle flying does not lean on the stops
    const StateVector& x = cl.state.x;
    servo_excess = std::max({servo_excess, std::fabs(swash_servo_output(P, x[kServoCol], x[kServoCol + 2])) / P.d_col_max_rad,
                             std::fabs(swash_servo_output(P, x[kServoLat], x[kServoLat + 2])) / P.d_lat_max_rad,
                             std::fabs(swash_servo_output(P, x[kServoLon], x[kServoLon + 2])) / P.d_lon_max_rad,
                             std::fabs(x[kServoTr]) / P.d_r_cmd_max_rad});
    const bool sat = std::fabs(u.d_col_rad) == P.d_col_max_rad || std::fabs(u.d_lat_rad) == P.d_lat_max_rad ||
                     std::fabs(u.d_lon_rad) == P.d_lon_max_rad || std::fabs(u.d_r_cmd_rad) == P.d_r_cmd_max_rad ||
                     u.d_t == 0.0 || u.d_t == 1.0;
    saturated += sat;
    ++n;
    err2 += (cmd.v_world_m_s - y.v_world_m_s).squaredNorm();
    err_max = std::max(err_max, (cmd.v_world_m_s - y.v_world_m_s).norm());
    dOmega = std::max(dOmega, std::fabs(y.rotor_speed_rad_s - 167.0));
  }
  const double rms = std::sqrt(err2 / n);
  // command rms: the three sinusoids' amplitudes / sqrt(2)
  const double cmd_rms = std::sqrt((1.5 * 1.5 + 1.0 * 1.0 + 0.5 * 0.5) / 2.0);
  std::printf("60 s gentle manoeuvres: velocity error rms %.3f m/s (command rms %.3f), max %.3f m/s, saturated samples %d of %d,"
              " max |Omega-167| %.3f rad/s, max servo output / range %.3f\n",
              rms, cmd_rms, err_max, saturated, n, dOmega, servo_excess);
  // The velocity loop rises in ~2 s, so 10-20 s sinusoids lag by 20-30 deg: the error is mostly
  // that lag. Bounded, well below the command itself.
  EXPECT_LT(rms, 0.5 * cmd_rms);
  EXPECT_LT(err_max, 1.0);
  EXPECT_EQ(saturated, 0);
  EXPECT_LT(servo_excess, 1.0);
  EXPECT_LT(dOmega, 3.0);
}

// ------------------------------------------------------------------------------------------
TEST(HeliClosedLoop, T12GovernorSetpointStep) {
  const Environment env = sea_level();
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
  ClosedLoop cl(env, ic, ff_hover(env));
  const double dOm = 100.0 * 2 * kPi / 60.0;  // +100 rpm
  cl.ad.set_rotor_speed_setpoint(167.0 + dOm);
  std::vector<double> t, v;
  for (int k = 0; k < 8000; ++k) {
    const Outputs y = cl.advance(VelocityCommand{});
    t.push_back(k * 1e-3);
    v.push_back(y.rotor_speed_rad_s - 167.0);
  }
  const StepMetrics m = step_metrics(t, v, dOm);
  std::printf("governor +100 rpm step: 90%% rise %.3f s (spec 1.25), overshoot %.2f %% (spec ~5), final %.4f of %.4f rad/s\n", m.t90,
              m.overshoot_pct, m.final_value, dOm);
  EXPECT_GT(m.t90, 0.8);
  EXPECT_LT(m.t90, 1.7);
  EXPECT_GT(m.overshoot_pct, 2.0);
  EXPECT_LT(m.overshoot_pct, 10.0);
  EXPECT_NEAR(m.final_value, dOm, 0.05 * dOm);
}

// ------------------------------------------------------------------------------------------
TEST(HeliClosedLoop, StepSizeCheck1msVersusHalfMs) {
  // Section 5: a 10 s closed-loop run with velocity and yaw-rate steps at 1 ms and at 0.5 ms,
  // the same 500 Hz controller (every 2nd resp. 4th step), agrees to < 1e-6 m and < 1e-7.
  const Environment env = sea_level();
  const InitialCondition ic = initial_state_hover_trim(params(), env, Eigen::Vector3d(0, 0, 50), 0.0);
  auto run = [&](double dt, int per) {
    ClosedLoop cl(env, ic, ff_hover(env));
    cl.dt = dt;
    cl.steps_per_update = per;
    VelocityCommand cmd;
    cmd.v_world_m_s = Eigen::Vector3d(2.0, -1.0, 0.5);
    cmd.psi_dot_rad_s = 0.3;
    const int64_t n = static_cast<int64_t>(10.0 / dt + 0.5);
    for (int64_t k = 0; k < n; ++k) cl.advance(cmd);
    return cl.outputs();
  };
  const Outputs a = run(0.001, 2), b = run(0.0005, 4);
  const double dp = (a.p_world_m - b.p_world_m).norm();
  const double dq = (a.q_world_body - b.q_world_body).norm();
  std::printf("step-size check 10 s: |dp| %.3e m, |dq| %.3e (spec reference 2e-10 m)\n", dp, dq);
  EXPECT_LT(dp, 1e-6);
  EXPECT_LT(dq, 1e-7);
  EXPECT_GT((a.p_world_m - ic.state.p_ned_m()).norm(), 5.0);  // it did fly
}

TEST(HeliClosedLoop, DeterministicBitIdenticalRuns) {
  const Environment env = project_env();
  auto run = [&]() {
    const InitialCondition ic = initial_state_on_ground(params(), env, 0, 0, 0);
    ClosedLoop cl(env, ic, ff_hover(env));
    VelocityCommand cmd;
    cmd.v_world_m_s = Eigen::Vector3d(0.5, 0.2, 1.0);
    cmd.psi_dot_rad_s = 0.2;
    for (int k = 0; k < 4000; ++k) cl.advance(cmd);
    return cl.full_state();
  };
  const std::vector<double> a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}
