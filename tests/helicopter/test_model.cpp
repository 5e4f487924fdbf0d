// Open-loop model checks: helicopter-model.md Section 7.4 T2-T9, T11, free fall, load
// torque signs, hook-spring coupling, wind, ground contact, corrections, determinism.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <cstring>

#include "heli_test_util.hpp"
#include "tandem/helicopter/inflow.hpp"

using namespace heli_test;

namespace {
InflowConstants main_rotor_inflow(const Params& p) {
  InflowConstants c;
  c.a_sigma = p.a_mr_1_rad * p.sigma();
  c.eta_w = p.eta_w;
  c.C_T_max = p.C_T_max;
  c.eps_lambda = p.eps_lambda;
  return c;
}
StateVector deriv(const Params& P, const State& s, const ServoInputs& u, const Environment& env,
                  const Eigen::Vector3d& F_world = Eigen::Vector3d::Zero(), ModelDiagnostics* d = nullptr) {
  return state_derivative(P, s.x, s.lambda0_warm, saturate(P, u), env, HookInput{}, 0.0, F_world, d);
}
Params no_ground() {
  Params p = params();
  p.ground.enabled = false;
  return p;
}
}  // namespace

// ---------------------------------------------------------------- T2 inflow
TEST(HeliModel, T2InflowHoverValue) {
  const InflowSolution s = solve_inflow(main_rotor_inflow(params()), 0.0, 0.0, 0.099905, 0.035);
  EXPECT_NEAR(s.lambda0, 0.034292, 5e-7);
  EXPECT_NEAR(s.C_T, 0.0021167, 5e-8);
  EXPECT_FALSE(s.used_bisection);
  EXPECT_LE(s.iterations, 20);
}

TEST(HeliModel, T2InflowGridAlwaysFiniteRoot) {
  const InflowConstants c = main_rotor_inflow(params());
  int n = 0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 30; ++j) {
      for (int k = 0; k <= 20; ++k) {
        const double mu = 0.2 * i / 20.0, mu_z = -0.15 + 0.3 * j / 30.0, th = -0.183 + 0.366 * k / 20.0;
        const InflowSolution s = solve_inflow(c, mu, mu_z, th, 0.035);
        ASSERT_TRUE(std::isfinite(s.lambda0)) << mu << " " << mu_z << " " << th;
        ASSERT_LT(std::fabs(inflow_residual(c, mu, mu_z, th, s.lambda0)), 1e-6) << mu << " " << mu_z << " " << th;
        ++n;
      }
    }
  }
  EXPECT_EQ(n, 21 * 31 * 21);
}

TEST(HeliModel, T2InflowBisectionFallbackFindsTheSameRoot) {
  InflowConstants c = main_rotor_inflow(params());
  const InflowSolution newton = solve_inflow(c, 0.05, 0.01, 0.08, 0.035);
  c.max_iterations = 2;  // Newton cannot converge in 2 iterations from this start
  const InflowSolution bis = solve_inflow(c, 0.05, 0.01, 0.08, 0.035);
  EXPECT_TRUE(bis.used_bisection);
  EXPECT_NEAR(bis.lambda0, newton.lambda0, 1e-8);
}

// ---------------------------------------------------------------- T3 / T4 hover
TEST(HeliModel, T3HoverAccelerationsWithRoundedTableInputs) {
  const Params P = no_ground();
  // Section 7.2 hover values as printed.
  State s;
  s.x.setZero();
  s.x.segment<3>(kPn) = Eigen::Vector3d(0, 0, -100);
  s.x.segment<4>(kQuat) = Eigen::Vector4d(0.9990846, 0.0427774, 0, 0);
  s.x[kB1] = 0.0082465;
  s.x[kOmega] = 167;
  const ServoInputs u{0.099905, 0.0019635, 0.0, 0.078952, 0.57382};
  set_servos_at_rest(P, u, s.x);
  const StateVector xd = deriv(P, s, u, sea_level());
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(xd[kVb + i]), 1e-2) << "v_dot " << i;
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(xd[kWb + i]), 1e-2) << "w_dot " << i;
  EXPECT_LT(std::fabs(xd[kA1]), 1e-3);
  EXPECT_LT(std::fabs(xd[kB1]), 1e-3);
  EXPECT_LT(std::fabs(xd[kOmega]), 1e-2);
  // and the exactly solved trim: all below 1e-9
  const TrimResult t = solve_trim(P, sea_level());
  ASSERT_TRUE(t.converged);
  const StateVector xt = deriv(P, t.state, t.inputs, sea_level());
  for (int i : {int(kVb), kVb + 1, kVb + 2, int(kWb), kWb + 1, kWb + 2, int(kA1), int(kB1), int(kOmega)}) EXPECT_LT(std::fabs(xt[i]), 1e-9) << i;
}

TEST(HeliModel, T4OpenLoopHoverHold3s) {
  const TrimResult t = solve_trim(params(), sea_level());
  State s = t.state;
  double worst_v = 0, worst_Omega = 0;
  for (int k = 0; k < 3000; ++k) {
    s = step(params(), s, t.inputs, sea_level(), HookInput{}).state;
    const Outputs y = world_outputs(params(), s);
    worst_v = std::max(worst_v, y.v_world_m_s.norm());
    worst_Omega = std::max(worst_Omega, std::fabs(y.rotor_speed_rad_s - 167.0));
  }
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_Omega, 1e-9);
}

// ---------------------------------------------------------------- T6 / T7 linear hover
TEST(HeliModel, T6LinearHoverModes) {
  const TrimResult t = solve_trim(params(), sea_level());
  const Eigen::Matrix<double, 12, 12> A = hover_jacobian(params(), sea_level(), t);
  Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> es(A);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + 12);
  std::printf("hover eigenvalues (sea level, 12 states):");
  for (const auto& e : ev) std::printf(" (%.3f%+.3fj)", e.real(), e.imag());
  std::printf("\n");
  const std::vector<std::complex<double>> want = {{-4.18, 19.74}, {-4.18, 14.07}, {-2.11, 0}, {-0.81, 0}, {-0.59, 0},
                                                  {-0.057, 0.149}, {-0.016, 0.157}, {0, 0}};
  for (const auto& w : want) {
    double best = 1e9;
    for (const auto& e : ev) best = std::min(best, std::abs(e - w));
    // 2 % of the magnitude (at least 0.005): the spec prints 2-3 digits
    EXPECT_LT(best, std::max(0.02 * std::abs(w), 0.005)) << "eigenvalue " << w;
  }
  for (const auto& e : ev) EXPECT_LT(e.real(), 1e-6) << "unstable root " << e;
  // C1 off adds a root near +0.11 (Section 7.4 T6).
  Params p1 = params();
  p1.corrections.c1_flap_away_from_side_wind = false;
  const TrimResult t1 = solve_trim(p1, sea_level());
  ASSERT_TRUE(t1.converged);
  Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> es1(hover_jacobian(p1, sea_level(), t1));
  double max_real = -1e9;
  for (int i = 0; i < 12; ++i) max_real = std::max(max_real, es1.eigenvalues()[i].real());
  EXPECT_NEAR(max_real, 0.11, 0.01);
}

TEST(HeliModel, T7HoverDerivatives) {
  const Params P = no_ground();
  const TrimResult t = solve_trim(P, sea_level());
  const Eigen::Matrix<double, 12, 12> A = hover_jacobian(P, sea_level(), t);
  EXPECT_TRUE(near_rel(A(2, 2), -0.81, 0.02, 0)) << "Z_w";
  EXPECT_TRUE(near_rel(A(1, 1), -0.113, 0.02, 0)) << "Y_v";
  EXPECT_TRUE(near_rel(A(5, 5), -0.96, 0.02, 0)) << "N_r";
  // input derivatives by central differences on the commands (servos at rest = outputs)
  auto d_in = [&](int out_index, int input) {
    const double h = 1e-6;
    auto eval = [&](double dlt) {
      ServoInputs u = t.inputs;
      double* f[5] = {&u.d_col_rad, &u.d_lat_rad, &u.d_lon_rad, &u.d_r_cmd_rad, &u.d_t};
      *f[input] += dlt;
      State s = t.state;
      set_servos_at_rest(P, u, s.x);
      return deriv(P, s, u, sea_level())[out_index];
    };
    return (eval(h) - eval(-h)) / (2 * h);
  };
  EXPECT_TRUE(near_rel(d_in(kVb + 2, 0), -132, 0.02, 0)) << "Z_col";
  EXPECT_TRUE(near_rel(d_in(kA1, 2), 35.07, 0.005, 0)) << "a1 / d_lon";
  EXPECT_TRUE(near_rel(d_in(kB1, 1), 35.07, 0.005, 0)) << "b1 / d_lat";
  EXPECT_TRUE(near_rel(d_in(kOmega, 4), 168.8, 0.005, 0)) << "Omega / d_t";
  EXPECT_TRUE(near_rel(d_in(kOmega, 0), -464, 0.02, 0)) << "Omega / d_col";
}

// ---------------------------------------------------------------- T8 roll authority
TEST(HeliModel, T8RollRateAuthority) {
  const TrimResult t = solve_trim(params(), sea_level());
  ServoInputs u = t.inputs;
  u.d_lat_rad = 0.096;
  State s = t.state;
  double pmin = 1e9, pmax = -1e9, psum = 0;
  int n = 0;
  for (int k = 1; k <= 800; ++k) {
    s = step(params(), s, u, sea_level(), HookInput{}).state;
    if (k >= 300) {
      const double p = s.x[kWb];
      pmin = std::min(pmin, p);
      pmax = std::max(pmax, p);
      psum += p;
      ++n;
    }
  }
  // spec: 2.4 .. 3.7 rad/s between 0.3 and 0.8 s about a mean of 3.2 rad/s
  EXPECT_NEAR(pmin, 2.4, 0.15);
  EXPECT_NEAR(pmax, 3.7, 0.15);
  EXPECT_NEAR(psum / n, 3.2, 0.1);
  EXPECT_NEAR(params().B_nom_rad_rad * 0.096 / (16.0 / (params().gamma_fb * 167.0)), 3.37, 0.005);
}

// ---------------------------------------------------------------- T9 servo
TEST(HeliModel, T9SwashServoStepAndPhase) {
  const Params& P = params();
  // Unit step through the model's own servo states (the rest of the plant is irrelevant).
  const TrimResult t = solve_trim(P, sea_level());
  State s = t.state;
  ServoInputs u = t.inputs;
  u.d_col_rad = t.inputs.d_col_rad + 0.05;
  for (int k = 0; k < 1000; ++k) s = step(P, s, u, sea_level(), HookInput{}).state;
  EXPECT_NEAR(swash_servo_output(P, s.x[kServoCol], s.x[kServoCol + 2]), u.d_col_rad, 1e-6);
  // Frequency response of the realisation, A and B by finite differences of the derivative.
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  const double h = 1e-6;
  ServoInputs u0 = t.inputs;
  State s0 = t.state;
  const StateVector f0 = deriv(P, s0, u0, sea_level());
  for (int j = 0; j < 3; ++j) {
    State sp = s0;
    sp.x[kServoCol + j] += h;
    A.col(j) = (deriv(P, sp, u0, sea_level()).segment<3>(kServoCol) - f0.segment<3>(kServoCol)) / h;
  }
  ServoInputs up = u0;
  up.d_col_rad += h;
  B = (deriv(P, s0, up, sea_level()).segment<3>(kServoCol) - f0.segment<3>(kServoCol)) / h;
  const Eigen::RowVector3d Cm(swash_servo_output(P, 1, 0), 0, swash_servo_output(P, 0, 1));
  auto H = [&](double w) {
    const Eigen::Matrix3cd M = std::complex<double>(0, w) * Eigen::Matrix3cd::Identity() - A.cast<std::complex<double>>();
    return (Cm.cast<std::complex<double>>() * M.inverse() * B.cast<std::complex<double>>())(0, 0);
  };
  EXPECT_NEAR(std::abs(H(1e-6)), 1.0, 1e-4);
  EXPECT_NEAR(std::arg(H(30.0)) * 180 / kPi, -96.0, 0.5);
}

// ---------------------------------------------------------------- T11 frames
TEST(HeliModel, T11FramesHeadingAndVelocity) {
  TrimRequest rq;
  rq.psi_world_rad = -30 * kDeg;  // NED psi = +30 deg
  const TrimResult t = solve_trim(params(), sea_level(), rq);
  ASSERT_TRUE(t.converged);
  const Eigen::Vector3d e_ned = euler_from_quat(t.state.quat_ned_frd());
  EXPECT_NEAR(e_ned[2], 30 * kDeg, 1e-12);
  const Outputs y = world_outputs(params(), t.state);
  EXPECT_NEAR(y.psi_rad, -30 * kDeg, 1e-12);
  EXPECT_NEAR(y.phi_rad, t.phi_rad, 1e-12);
  EXPECT_NEAR(y.phi_rad, 4.9034 * kDeg, 1e-5);
  // Ground velocity N -> W.
  State s = t.state;
  const Eigen::Matrix3d R = rotation_from_quat(s.quat_ned_frd());
  s.x.segment<3>(kVb) = R.transpose() * Eigen::Vector3d(1, 0, 0);
  EXPECT_TRUE(world_outputs(params(), s).v_world_m_s.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  s.x.segment<3>(kVb) = R.transpose() * Eigen::Vector3d(0, 1, 0);
  EXPECT_TRUE(world_outputs(params(), s).v_world_m_s.isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  // Quaternion and rates per Section 2.3.
  const Eigen::Vector4d qn = t.state.quat_ned_frd();
  EXPECT_TRUE(y.q_world_body.isApprox(Eigen::Vector4d(qn[0], qn[1], -qn[2], -qn[3]), 1e-15));
  s.x.segment<3>(kWb) = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_TRUE(world_outputs(params(), s).omega_body_rad_s.isApprox(Eigen::Vector3d(0.1, -0.2, -0.3), 1e-15));
  // The world rotation of the published quaternion maps FLU body vectors to W consistently.
  const Eigen::Matrix3d Rw = rotation_from_quat(y.q_world_body);
  const Eigen::Matrix3d T = T_world_from_ned();
  EXPECT_TRUE(Rw.isApprox(T * R * T, 1e-14));
  // Joint 0.2 m below the CG along body z.
  EXPECT_NEAR((y.joint_p_world_m - y.p_world_m).norm(), 0.2, 1e-14);
  EXPECT_NEAR((Rw.transpose() * (y.joint_p_world_m - y.p_world_m)).z(), -0.2, 1e-14);
}

// ---------------------------------------------------------------- free fall
TEST(HeliModel, FreeFallWithRotorStoppedIsG) {
  Params P = no_ground();
  const Environment env = project_env();
  State s;
  s.x.setZero();
  s.x.segment<3>(kPn) = Eigen::Vector3d(0, 0, -200);
  s.x.segment<4>(kQuat) = quat_from_euler(0.1, -0.05, 0.7);
  s.x[kOmega] = 0.0;
  const ServoInputs u{0.05, 0.02, -0.01, 0.1, 0.0};  // any pitch: a stopped rotor makes no force
  set_servos_at_rest(P, u, s.x);
  const StateVector xd = deriv(P, s, u, env);
  const Eigen::Vector3d a_world = rotation_from_quat(s.quat_ned_frd()) * xd.segment<3>(kVb);
  EXPECT_NEAR(a_world.x(), 0.0, 1e-12);
  EXPECT_NEAR(a_world.y(), 0.0, 1e-12);
  EXPECT_NEAR(a_world.z(), env.g_m_s2, 1e-12);  // NED: down
  // Integrated: 1 s with the airframe drag (fuselage, stabilizer, fin) switched off falls 0.5 g t^2.
  P.S_x_fus_m2 = P.S_y_fus_m2 = P.S_z_fus_m2 = P.S_ht_m2 = P.S_vf_m2 = 0.0;
  State f = s;
  for (int k = 0; k < 1000; ++k) f = step(P, f, u, env, HookInput{}).state;
  const Outputs y = world_outputs(P, f);
  EXPECT_NEAR(y.v_world_m_s.z(), -env.g_m_s2 * 1.0, 1e-9);
  EXPECT_NEAR(y.p_world_m.z(), 200.0 - 0.5 * env.g_m_s2, 1e-9);
  EXPECT_NEAR(y.rotor_speed_rad_s, 0.0, 1e-12);
}

// ---------------------------------------------------------------- load torque signs
TEST(HeliModel, LoadTorqueSignPerBodyAxis) {
  const Params P = no_ground();
  const TrimResult t = solve_trim(P, sea_level());
  State s = t.state;
  // Level attitude so body and world axes align (FRD x = N, y = E).
  s.x.segment<4>(kQuat) = Eigen::Vector4d(1, 0, 0, 0);
  const StateVector x0 = deriv(P, s, t.inputs, sea_level());
  const double F = 10.0;
  const double l = P.l_joint_m;
  // Pull forward (+x body): nose up (FRD q_dot > 0, FLU pitch rate negative): M = +l F.
  {
    const StateVector x1 = deriv(P, s, t.inputs, sea_level(), Eigen::Vector3d(F, 0, 0));
    EXPECT_NEAR((x1[kWb + 1] - x0[kWb + 1]) * P.Iyy_kg_m2, +l * F, 1e-9);
    EXPECT_NEAR(x1[kWb] - x0[kWb], 0.0, 1e-9);
    EXPECT_NEAR(x1[kWb + 2] - x0[kWb + 2], 0.0, 1e-9);
    EXPECT_NEAR((x1[kVb] - x0[kVb]) * P.m_kg, F, 1e-9);  // X_l = F_u (the project adds it)
  }
  // Pull to the right (FRD +y = world -y): roll left, L = -l F.
  {
    const StateVector x1 = deriv(P, s, t.inputs, sea_level(), Eigen::Vector3d(0, -F, 0));
    EXPECT_NEAR((x1[kWb] - x0[kWb]) * P.Ixx_kg_m2, -l * F, 1e-9);
    EXPECT_NEAR(x1[kWb + 1] - x0[kWb + 1], 0.0, 1e-9);
    EXPECT_NEAR((x1[kVb + 1] - x0[kVb + 1]) * P.m_kg, F, 1e-9);
  }
  // Pull down along body z: through the CG, no moment, adds weight.
  {
    const StateVector x1 = deriv(P, s, t.inputs, sea_level(), Eigen::Vector3d(0, 0, -F));
    EXPECT_NEAR(x1[kWb] - x0[kWb], 0.0, 1e-12);
    EXPECT_NEAR(x1[kWb + 1] - x0[kWb + 1], 0.0, 1e-12);
    EXPECT_NEAR(x1[kWb + 2] - x0[kWb + 2], 0.0, 1e-12);
    EXPECT_NEAR((x1[kVb + 2] - x0[kVb + 2]) * P.m_kg, F, 1e-9);
  }
  // In FLU the same moment is [+l F_y', -l F_x', 0] (Section 6.1), for a general pull.
  {
    const Eigen::Vector3d Fw(3.0, -4.0, -12.0);  // level: FLU body = W
    const StateVector x1 = deriv(P, s, t.inputs, sea_level(), Fw);
    const Eigen::Vector3d dM_frd((x1[kWb] - x0[kWb]) * P.Ixx_kg_m2, (x1[kWb + 1] - x0[kWb + 1]) * P.Iyy_kg_m2,
                                 (x1[kWb + 2] - x0[kWb + 2]) * P.Izz_kg_m2);
    const Eigen::Vector3d dM_flu = flip_yz(dM_frd);
    EXPECT_TRUE(dM_flu.isApprox(Eigen::Vector3d(l * Fw.y(), -l * Fw.x(), 0.0), 1e-9)) << dM_flu.transpose();
  }
}

// ---------------------------------------------------------------- hook spring coupling
TEST(HeliModel, HookSpringIsEvaluatedAgainstTheJointInsideEveryStage) {
  const Params P = no_ground();
  const TrimResult t = solve_trim(P, project_env());
  const physics::PointState j = joint_state_world(P, t.state);
  HookInput hook;
  hook.attached = true;
  hook.spring = physics::SpringDamperParams{10000.0, 0.2, 0.1, false};
  hook.node1_world.p_world_m = j.p_world_m + Eigen::Vector3d(0.01, 0.0, -0.101);
  hook.node1_world.v_world_m_s = Eigen::Vector3d(0.5, -0.2, 0.1);
  // Stage derivative with the hook at tau equals the derivative with the law evaluated by hand.
  for (double tau : {0.0, 0.0005, 0.001}) {
    const physics::PointState n = physics::extrapolate(hook.node1_world, tau);
    const Eigen::Vector3d F = physics::spring_damper_force_on_a(hook.spring, j.p_world_m, j.v_world_m_s, n.p_world_m, n.v_world_m_s);
    ModelDiagnostics dh, df;
    const StateVector a = state_derivative(P, t.state.x, t.state.lambda0_warm, t.inputs, project_env(), hook, tau,
                                           Eigen::Vector3d::Zero(), &dh);
    const StateVector b = state_derivative(P, t.state.x, t.state.lambda0_warm, t.inputs, project_env(), HookInput{}, 0.0, F, &df);
    EXPECT_TRUE(dh.load_force_world_n.isApprox(F, 1e-14));
    EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0) << "tau " << tau;
  }
  // The step's reported force is the RK4 mean of the stage forces, not the start-of-step force.
  const StepResult r = step(P, t.state, t.inputs, project_env(), hook);
  const Eigen::Vector3d F0 = physics::spring_damper_force_on_a(hook.spring, j.p_world_m, j.v_world_m_s,
                                                               hook.node1_world.p_world_m, hook.node1_world.v_world_m_s);
  // The stage forces are linear in tau to first order, so their RK4 mean is the law evaluated
  // with node 1 extrapolated to dt/2 (the helicopter's own motion within 1 ms is negligible).
  const physics::PointState n_mid = physics::extrapolate(hook.node1_world, 0.0005);
  const Eigen::Vector3d F_mid = physics::spring_damper_force_on_a(hook.spring, j.p_world_m, j.v_world_m_s, n_mid.p_world_m,
                                                                  n_mid.v_world_m_s);
  EXPECT_GT((F_mid - F0).norm(), 0.2);
  EXPECT_LT((r.load_force_world_n - F_mid).norm(), 0.01) << (r.load_force_world_n - F0).transpose();
  // and a fast descent of node 1 (2 m/s) stretches by 1 mm on the mean: 10 N more pull down
  HookInput fast = hook;
  fast.node1_world.v_world_m_s = Eigen::Vector3d(0, 0, -2.0);
  const Eigen::Vector3d F0f = physics::spring_damper_force_on_a(hook.spring, j.p_world_m, j.v_world_m_s,
                                                                fast.node1_world.p_world_m, fast.node1_world.v_world_m_s);
  const StepResult rf = step(P, t.state, t.inputs, project_env(), fast);
  EXPECT_NEAR(rf.load_force_world_n.z() - F0f.z(), -10.0, 0.1);
  // Detached: no force at all, identical to a plain step.
  HookInput off = hook;
  off.attached = false;
  const StepResult r0 = step(P, t.state, t.inputs, project_env(), off);
  const StepResult r1 = step(P, t.state, t.inputs, project_env(), HookInput{});
  EXPECT_EQ(r0.state.to_vector(), r1.state.to_vector());
  EXPECT_EQ(r0.load_force_world_n.norm(), 0.0);
}

TEST(HeliModel, HookSpringStateExchangeIsStableWithAnUndampedStiffSpring) {
  // dds-runtime.md B.1.3 E1 in 3-D: the helicopter (rotor stopped, no aerodynamics, no gravity)
  // and a 1 kg mass on the 10 kN/m hook spring, c = 0, each integrated by its own RK4 with the
  // partner's exchanged state extrapolated. Energy must stay bounded over 20 s.
  Params P = no_ground();
  P.S_x_fus_m2 = P.S_y_fus_m2 = P.S_z_fus_m2 = P.S_ht_m2 = P.S_vf_m2 = 0.0;
  Environment env = project_env();
  env.g_m_s2 = 0.0;
  State h;
  h.x.setZero();
  h.x.segment<4>(kQuat) = Eigen::Vector4d(1, 0, 0, 0);
  h.x[kOmega] = 0.0;
  const physics::SpringDamperParams spring{10000.0, 0.0, 0.1, false};
  const double m_load = 1.0;
  physics::PointState load;
  load.p_world_m = joint_state_world(P, h).p_world_m + Eigen::Vector3d(0, 0, -0.11);  // 1 cm stretch
  auto energy = [&](const State& s, const physics::PointState& ld) {
    const Outputs y = world_outputs(P, s);
    const Eigen::Vector3d w = s.omega_body_frd_rad_s();
    const double ke = 0.5 * P.m_kg * y.v_world_m_s.squaredNorm() + 0.5 * m_load * ld.v_world_m_s.squaredNorm() +
                      0.5 * (P.Ixx_kg_m2 * w.x() * w.x() + P.Iyy_kg_m2 * w.y() * w.y() + P.Izz_kg_m2 * w.z() * w.z());
    const double r = (y.joint_p_world_m - ld.p_world_m).norm();
    return ke + 0.5 * spring.k_n_m * (r - spring.rest_length_m) * (r - spring.rest_length_m);
  };
  const double E0 = energy(h, load);
  double E_max = E0;
  const double dt = 0.001;
  for (int k = 0; k < 20000; ++k) {
    const physics::PointState joint = joint_state_world(P, h);  // exchanged at t_k
    const physics::PointState node = load;
    HookInput hook{true, node, spring};
    const State h_next = step(P, h, ServoInputs{}, env, hook, dt).state;
    // Load: RK4 with the joint extrapolated; force on the load is -F_on_joint.
    auto acc = [&](const physics::PointState& l, double tau) {
      const physics::PointState jt = physics::extrapolate(joint, tau);
      return Eigen::Vector3d(-physics::spring_damper_force_on_a(spring, jt.p_world_m, jt.v_world_m_s, l.p_world_m,
                                                                l.v_world_m_s) / m_load);
    };
    const physics::PointState l0 = load;
    const Eigen::Vector3d k1v = acc(l0, 0), k1p = l0.v_world_m_s;
    physics::PointState l1{l0.p_world_m + 0.5 * dt * k1p, l0.v_world_m_s + 0.5 * dt * k1v};
    const Eigen::Vector3d k2v = acc(l1, 0.5 * dt), k2p = l1.v_world_m_s;
    physics::PointState l2{l0.p_world_m + 0.5 * dt * k2p, l0.v_world_m_s + 0.5 * dt * k2v};
    const Eigen::Vector3d k3v = acc(l2, 0.5 * dt), k3p = l2.v_world_m_s;
    physics::PointState l3{l0.p_world_m + dt * k3p, l0.v_world_m_s + dt * k3v};
    const Eigen::Vector3d k4v = acc(l3, dt), k4p = l3.v_world_m_s;
    load.p_world_m = l0.p_world_m + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    load.v_world_m_s = l0.v_world_m_s + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    h = h_next;
    E_max = std::max(E_max, energy(h, load));
    ASSERT_TRUE(std::isfinite(E_max));
  }
  const double E_end = energy(h, load);
  // E1 measured 1.104 over 60 s for 10 kg / 1 kg; a held force diverges within 30 s.
  EXPECT_LT(E_max / E0, 1.15);
  EXPECT_GT(E_end / E0, 0.9);
}

// ---------------------------------------------------------------- wind
TEST(HeliModel, WindEntersAerodynamicsOnlyAsAirspeed) {
  const Params P = no_ground();
  const TrimResult t = solve_trim(P, project_env());
  Environment windy = project_env();
  windy.wind_world_m_s = Eigen::Vector3d(0, 5.5, 0);
  // A helicopter moving with the wind in calm air is the same air-relative case as at rest in wind:
  // identical forces and moments, kinematics differ only by the ground velocity.
  State moving = t.state;
  const Eigen::Matrix3d R = rotation_from_quat(t.state.quat_ned_frd());
  moving.x.segment<3>(kVb) = R.transpose() * flip_yz(Eigen::Vector3d(0, -5.5, 0));
  ModelDiagnostics dw, dm;
  deriv(P, t.state, t.inputs, windy, Eigen::Vector3d::Zero(), &dw);
  deriv(P, moving, t.inputs, project_env(), Eigen::Vector3d::Zero(), &dm);
  EXPECT_TRUE(dw.force_body_frd_n.isApprox(dm.force_body_frd_n, 1e-12));
  EXPECT_TRUE(dw.moment_body_frd_n_m.isApprox(dm.moment_body_frd_n_m, 1e-12));
  EXPECT_GT((dw.force_body_frd_n - t.diag.force_body_frd_n).norm(), 1.0);  // the wind does act
  // Kinematics use ground velocity: at rest in wind the position does not move at t_k.
  const StateVector xd = deriv(P, t.state, t.inputs, windy);
  EXPECT_EQ(xd.segment<3>(kPn).norm(), 0.0);
}

// ---------------------------------------------------------------- corrections off
TEST(HeliModel, PrintedFormReproducesLiteralHoverTrim) {
  Params p = params();
  p.corrections.c1_flap_away_from_side_wind = false;
  p.corrections.c2_stabilizer_lift_minus_sign = false;
  p.corrections.c3_fuselage_downwash_minus_sign = false;
  p.corrections.c4_rotor_speed_minus_r_dot = false;
  const TrimResult t = solve_trim(p, sea_level());
  ASSERT_TRUE(t.converged);
  EXPECT_NEAR(t.inputs.d_col_rad, 0.096697, 2e-6);
  EXPECT_NEAR(t.inputs.d_lat_rad, 0.0019428, 2e-7);
  EXPECT_NEAR(t.d_r_actual_rad, 0.175063, 2e-6);
  EXPECT_NEAR(t.inputs.d_t, 0.561358, 2e-6);
  EXPECT_NEAR(t.phi_rad / kDeg, 4.812, 1e-3);
  EXPECT_NEAR(t.b1_rad, 0.0081599, 2e-7);
  EXPECT_NEAR(t.diag.T_mr_N, 78.43, 0.01);
  EXPECT_NEAR(t.diag.Z_fus_N, -1.73, 0.01);
  // C5 off: the tail flow ratio loses its square root, which changes a forward-flight trim.
  Params p5 = params();
  p5.corrections.c5_tail_mu_square_root = false;
  TrimRequest fwd;
  fwd.v_ground_world_m_s = Eigen::Vector3d(10, 0, 0);
  const TrimResult a = solve_trim(params(), sea_level(), fwd), b = solve_trim(p5, sea_level(), fwd);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_GT(std::fabs(a.inputs.d_r_cmd_rad - b.inputs.d_r_cmd_rad), 1e-4);
}

// ---------------------------------------------------------------- ground contact
TEST(HeliModel, RestsStillOnTheGroundWithRotorIdling) {
  const Params& P = params();
  const Environment env = project_env();
  const InitialCondition ic = initial_state_on_ground(P, env, 3.0, -2.0, 0.6);
  const Outputs y0 = world_outputs(P, ic.state);
  EXPECT_NEAR(y0.p_world_m.z(), 0.25, 1e-4);
  EXPECT_TRUE(y0.weight_on_skids);
  EXPECT_NEAR(y0.psi_rad, 0.6, 1e-12);
  EXPECT_NEAR(y0.rotor_speed_rad_s, P.Omega_nom_rad_s, 1e-12);
  EXPECT_EQ(ic.inputs.d_col_rad, 0.0);
  State s = ic.state;
  Eigen::Vector3d p_settled = Eigen::Vector3d::Zero();
  double max_v_late = 0, max_w_late = 0;
  for (int k = 0; k < 12000; ++k) {
    s = step(P, s, ic.inputs, env, HookInput{}).state;
    const Outputs y = world_outputs(P, s);
    if (k == 1999) p_settled = y.p_world_m;
    if (k >= 2000) {
      max_v_late = std::max(max_v_late, y.v_world_m_s.norm());
      max_w_late = std::max(max_w_late, y.omega_body_rad_s.norm());
    }
  }
  const Outputs y = world_outputs(P, s);
  EXPECT_LT((y.p_world_m - y0.p_world_m).norm(), 2e-3) << "settling moved the vehicle";
  EXPECT_LT((y.p_world_m - p_settled).norm(), 1e-5) << "creeps after settling";
  EXPECT_LT(max_v_late, 1e-4);
  EXPECT_LT(max_w_late, 1e-3);
  EXPECT_NEAR(y.rotor_speed_rad_s, P.Omega_nom_rad_s, 1e-3);
  EXPECT_NEAR(y.psi_rad, 0.6, 1e-3);
  EXPECT_TRUE(y.weight_on_skids);
  EXPECT_NEAR(y.ground_normal_force_N, P.m_kg * env.g_m_s2, 0.01 * P.m_kg * env.g_m_s2);
}

TEST(HeliModel, LiftsOffSmoothlyUnderCollective) {
  const Params& P = params();
  const Environment env = project_env();
  const InitialCondition ic = initial_state_on_ground(P, env, 0, 0, 0);
  const TrimResult hover = solve_trim(P, env);
  State s = ic.state;
  double z_lift_time = -1, max_az = 0, prev_vz = 0, min_vz_after = 1e9;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    // Collective ramps from flat to 10 % above hover in 2 s; throttle and tail follow the
    // trim feed-forwards; cyclic at the hover trim.
    const double f = std::min(1.0, t / 2.0);
    ServoInputs u = hover.inputs;
    u.d_col_rad = f * 1.1 * hover.inputs.d_col_rad;
    u.d_r_cmd_rad = ic.inputs.d_r_cmd_rad + f * (hover.inputs.d_r_cmd_rad - ic.inputs.d_r_cmd_rad);
    u.d_t = ic.inputs.d_t + f * (hover.inputs.d_t - ic.inputs.d_t) + 3.7 * (u.d_col_rad - f * hover.inputs.d_col_rad);
    s = step(P, s, u, env, HookInput{}).state;
    const Outputs y = world_outputs(P, s);
    max_az = std::max(max_az, std::fabs(y.v_world_m_s.z() - prev_vz) / 1e-3);
    prev_vz = y.v_world_m_s.z();
    if (z_lift_time < 0 && !y.weight_on_skids) z_lift_time = t;
    if (z_lift_time > 0) min_vz_after = std::min(min_vz_after, y.v_world_m_s.z());
  }
  const Outputs y = world_outputs(P, s);
  EXPECT_GT(z_lift_time, 0.5);   // not before the thrust exceeds the weight
  EXPECT_LT(z_lift_time, 2.0);
  EXPECT_GT(y.p_world_m.z(), 0.6);  // climbing
  EXPECT_GT(min_vz_after, -0.05);   // no bounce back down after lift-off
  EXPECT_LT(max_az, 3.0);           // smooth: no contact impulse
}

TEST(HeliModel, SkidFrictionHoldsBelowTheCoulombLimitAndSlidesAbove) {
  const Params& P = params();
  const Environment env = project_env();
  const InitialCondition ic = initial_state_on_ground(P, env, 0, 0, 0);
  const double W = P.m_kg * env.g_m_s2;
  auto pull = [&](double F_horizontal) {
    // A soft horizontal spring at the joint held at a fixed far point: nearly constant force.
    const physics::PointState j = joint_state_world(P, ic.state);
    HookInput hook;
    hook.attached = true;
    hook.spring = physics::SpringDamperParams{20.0, 0.0, 10.0, true};
    hook.node1_world.p_world_m = j.p_world_m + Eigen::Vector3d(10.0 + F_horizontal / 20.0, 0, 0);
    State s = ic.state;
    for (int k = 0; k < 3000; ++k) s = step(P, s, ic.inputs, env, hook).state;
    return world_outputs(P, s).p_world_m.x() - world_outputs(P, ic.state).p_world_m.x();
  };
  EXPECT_LT(std::fabs(pull(0.8 * P.ground.friction_coefficient * W)), 0.005);
  // 1.5 x the limit: slides until the spring has relaxed to about the limit, (1.5 - 1) mu W / k = 1.2 m
  EXPECT_GT(pull(1.5 * P.ground.friction_coefficient * W), 0.8);
}

// ---------------------------------------------------------------- determinism, state I/O
TEST(HeliModel, StepIsDeterministicAndRestartableFromToVector) {
  const Params& P = params();
  const TrimResult t = solve_trim(P, project_env());
  ServoInputs u = t.inputs;
  u.d_lat_rad += 0.01;
  u.d_col_rad = 0.5;  // beyond the range: the step saturates it
  State a = t.state, b = t.state;
  for (int k = 0; k < 500; ++k) {
    a = step(P, a, u, project_env(), HookInput{}).state;
    b = step(P, State::from_vector(b.to_vector()), u, project_env(), HookInput{}).state;
  }
  const std::vector<double> va = a.to_vector(), vb = b.to_vector();
  ASSERT_EQ(va.size(), 36u);
  EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0);
  ServoInputs uc = u;
  uc.d_col_rad = P.d_col_max_rad;
  State c = t.state;
  for (int k = 0; k < 500; ++k) c = step(P, c, uc, project_env(), HookInput{}).state;
  EXPECT_EQ(c.to_vector(), va);
  EXPECT_NEAR(a.quat_ned_frd().norm(), 1.0, 1e-15);
  EXPECT_THROW(State::from_vector(std::vector<double>(35, 0.0)), std::invalid_argument);
}
