// Sign checks of the controller-notes errata: each test would fail with the paper's printed
// reading.
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace tandem::test {
namespace {

const GeometryLimits kLim{};

TEST(Errata, E1SeparatingTheVehiclesLiftsThePayload) {
  // dh/dd = -d/(4h): the payload rises when d grows. Compare the core's J_l and the paper's
  // printed "+ d/(4h)" term against a finite difference of eq. (4), along the separation
  // direction, at many configurations.
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> alpha_dist(-0.9, 0.9);
  for (int c = 0; c < 300; ++c) {
    const Vector8 q = random_q(rng, 1.0, 7.5, 0.3);
    const double alpha = alpha_dist(rng);
    const FormationVariables fv = formation_variables(q, kLim);
    const PayloadModel pm = payload_model(q, fv, alpha, 0.0);
    // Separate symmetrically: q_dot = J_d^T (unit rate of d).
    const Vector8 sep = fv.J_d.transpose();
    const double eps = 1e-6;
    const double dz_fd = (eq4_payload(q + eps * sep, alpha).z() - eq4_payload(q - eps * sep, alpha).z()) / (2 * eps);
    EXPECT_GT(dz_fd, 0.0) << c;
    EXPECT_NEAR(pm.J_l.row(2) * sep, dz_fd, 1e-6 * (1 + std::abs(dz_fd))) << c;
    // The printed sign: J_l + 2 (d/4h) u J_d gives the opposite z rate.
    const Eigen::Matrix<double, 3, 8> J_printed = pm.J_l + 2.0 * (fv.d_jac_m / (4.0 * fv.h_m)) * pm.u * fv.J_d;
    EXPECT_LT(J_printed.row(2) * sep, 0.0) << c;
  }
}

TEST(Errata, E2HeadingJacobiansAreUnitRowsOfEight) {
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.3, -2.0, 0.0, 8.0, -0.1;
  TaskSet ts;
  ctrl.tick(eq4_input(q, Vector8::Zero(), 0.0, 0.0), &ts);
  EXPECT_EQ(ts.J4.cols(), 8);
  EXPECT_EQ(ts.J4.row(1).sum(), 1.0);
  EXPECT_EQ(ts.J4(1, kPsi1), 1.0);
  EXPECT_EQ(ts.J4(2, kPsi2), 1.0);
  EXPECT_EQ(ts.J4.row(2).sum(), 1.0);
}

TEST(Errata, E3OrientationGainsFollowTheK1TanhK2Pattern) {
  // u4 = [g2*_dot - k_g2,1 tanh(k_g2,2 e_g2), psi_i*_dot - k_psi_i,1 tanh(k_psi_i,2 e_psi_i)]
  // with distinct gains, so that the printed k_2 tanh(k_2 ..) / k_1 tanh(k_1 ..) would differ.
  ControllerParams p = ControllerParams::section6();
  p.k_gamma2_1 = 0.3;
  p.k_gamma2_2 = 2.0;
  p.k_psi1_1 = 0.2;
  p.k_psi1_2 = 3.0;
  p.k_psi2_1 = 0.4;
  p.k_psi2_2 = 1.5;
  FormationController ctrl(p);
  Vector8 q;
  q << 1.0, 1.5, 8.0, 0.7, -1.0, -1.5, 8.0, -0.4;
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  in.reference.v_m_s = Vector3(0.8, 0.0, 0.0);  // straight, no turn: reference rates are 0
  in.reference.a_m_s2.setZero();
  TaskSet ts;
  const ControllerOutput out = ctrl.tick(in, &ts);
  const auto& tm = out.telemetry;
  EXPECT_NEAR(tm.gamma2_ref_rad, std::numbers::pi, 1e-15);
  EXPECT_DOUBLE_EQ(ts.u4(0), -0.3 * std::tanh(2.0 * tm.gamma2_error_rad));
  EXPECT_DOUBLE_EQ(ts.u4(1), -0.2 * std::tanh(3.0 * tm.psi_error_rad[0]));
  EXPECT_DOUBLE_EQ(ts.u4(2), -0.4 * std::tanh(1.5 * tm.psi_error_rad[1]));
  EXPECT_NE(ts.u4(0), -2.0 * std::tanh(2.0 * tm.gamma2_error_rad));
  EXPECT_NE(ts.u4(1), -0.2 * std::tanh(0.2 * tm.psi_error_rad[0]));
}

TEST(Errata, E4VehicleOneLeadsAndAngleErrorsAreWrapped) {
  // Section 6 start: vehicle 1 at x = 7, vehicle 2 at x = 5, so vehicle 1 is ahead when the
  // reference moves along +x: gamma2 = atan2(0, -2) = pi and gamma2* = atan2(0, v) + pi = pi.
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 7.0, 2.0, 6.0, 0.0, 5.0, 2.0, 6.0, 0.0;
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  in.reference.v_m_s = Vector3(0.5, 0.0, 0.0);
  in.reference.a_m_s2.setZero();
  ControllerOutput out = ctrl.tick(in);
  EXPECT_NEAR(out.telemetry.gamma2_rad, std::numbers::pi, 1e-15);
  EXPECT_NEAR(out.telemetry.gamma2_error_rad, 0.0, 1e-15);
  EXPECT_EQ(out.v_c(kPsi1), 0.0);
  // Slightly off on either side of pi: the error is small, never ~2 pi.
  for (double dy : {1e-3, -1e-3}) {
    Vector8 q2 = q;
    q2(kY2) += dy;
    ControllerInput i2 = eq4_input(q2, Vector8::Zero(), 0.0, 0.0);
    i2.reference = in.reference;
    out = ctrl.tick(i2);
    EXPECT_LT(std::abs(out.telemetry.gamma2_error_rad), 1e-3) << dy;
  }
  // Heading error across the +-pi cut: psi1 = pi - 0.01 vs psi1* = -pi + 0.01 -> -0.02.
  Vector8 q3 = q;
  q3(kPsi1) = std::numbers::pi - 0.01;
  ControllerInput i3 = eq4_input(q3, Vector8::Zero(), 0.0, 0.0);
  i3.reference.v_m_s = Vector3(-0.5, -0.5 * std::tan(0.01), 0.0);
  i3.reference.a_m_s2.setZero();
  out = ctrl.tick(i3);
  EXPECT_NEAR(out.telemetry.psi_error_rad[0], -0.02, 1e-9);
  // The reverse formation (vehicle 2 ahead) is an error of pi, commanded at the tanh limit.
  Vector8 q4 = q;
  std::swap(q4(kX1), q4(kX2));
  ControllerInput i4 = eq4_input(q4, Vector8::Zero(), 0.0, 0.0);
  i4.reference = in.reference;
  out = ctrl.tick(i4);
  EXPECT_NEAR(std::abs(out.telemetry.gamma2_error_rad), std::numbers::pi, 1e-12);
}

TEST(Errata, E5OverloadedVehicleOneMakesVehicleTwoClimb) {
  // f1/rho > f2/(1 - rho): vehicle 1 carries more than its share. The commanded gamma1 rate is
  // positive, and the command raises vehicle 2 relative to vehicle 1 (gamma1 = asin((z2-z1)/d)).
  const ControllerParams p = ControllerParams::section6();
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  struct Case {
    double f1, f2, rho;
    int sign;
  } cases[] = {{12.0, 8.0, 0.5, +1}, {8.0, 12.0, 0.5, -1}, {10.0, 10.0, 2.0 / 3.0, -1}, {14.0, 6.0, 2.0 / 3.0, +1}};
  for (const auto& k : cases) {
    FormationController ctrl(p);
    ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
    in.reference.p_m = in.payload_p_world_m;  // no tracking error: only the load share acts
    in.reference.v_m_s = Vector3(0.0, 0.0, 0.0);
    in.f1_n = k.f1;
    in.f2_n = k.f2;
    in.reference.rho = k.rho;
    TaskSet ts;
    const ControllerOutput out = ctrl.tick(in, &ts);
    const double expected = p.k_gamma1_1 * std::tanh(p.k_gamma1_2 * (k.f1 / k.rho - k.f2 / (1 - k.rho)));
    EXPECT_DOUBLE_EQ(out.telemetry.gamma1_rate_cmd_rad_s, expected);
    EXPECT_EQ(expected > 0 ? 1 : -1, k.sign);
    const double dz_rel = out.v_c(kZ2) - out.v_c(kZ1);
    EXPECT_EQ(dz_rel > 0 ? 1 : -1, k.sign) << k.f1 << " " << k.f2 << " " << k.rho;
    // gamma1 rate actually produced: J_gamma1 v_c equals the command (task 2 is met exactly).
    EXPECT_NEAR(ts.J2.row(1) * out.v_c, expected, 1e-15);
  }
}

TEST(Errata, E7ThresholdPerObstacle) {
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  const Vector3 xi_c = (q.segment<3>(0) + q.segment<3>(4) + in.payload_p_world_m) / 3.0;
  std::vector<ObstacleInput> obs(2);
  obs[0].p_world_m = xi_c + Vector3(2.5, 0, 0);  // V = exp(-3.125) = 0.044
  obs[1].p_world_m = xi_c + Vector3(0, 2.5, 0);
  obs[1].varsigma = 0.05;  // this one's own threshold is above its V
  in.obstacles = obs;
  TaskSet ts;
  const ControllerOutput out = ctrl.tick(in, &ts);
  EXPECT_EQ(out.telemetry.active_obstacles, 1u);
  EXPECT_EQ(ctrl.active_obstacle_flags()[0], 1);
  EXPECT_EQ(ctrl.active_obstacle_flags()[1], 0);
  EXPECT_DOUBLE_EQ(out.telemetry.potential_V, std::exp(-2.5 * 2.5 / 2.0));
  // J1 comes from obstacle 0 alone: it points along x only.
  EXPECT_EQ(ts.J1(kY1) + ts.J1(kY2), 0.0);
}

TEST(Errata, E8ActivationRadiusOfSection6) {
  // a = 2, n = 2, varsigma = 0.001: V_i >= varsigma within sqrt(2 ln 1000) = 3.717 m.
  const double r = std::sqrt(2.0 * std::log(1000.0));
  EXPECT_NEAR(r, 3.717, 5e-4);
  const PotentialThreshold thr = make_threshold(0.001);
  const Vector3 c(1.0, 2.0, 3.0);
  for (const Vector3& dir : {Vector3(1, 0, 0), Vector3(0, 0.6, 0.8), Vector3(-0.48, 0.6, -0.64)}) {
    EXPECT_TRUE(obstacle_potential(c, c + (r - 1e-6) * dir, PotentialShape{}, thr).active);
    EXPECT_FALSE(obstacle_potential(c, c + (r + 1e-6) * dir, PotentialShape{}, thr).active);
  }
  // The notes' check against the paper's "detected at t = 49.6": the desired formation centre
  // (payload reference + 2h/3 up, level formation) enters the activation radius of [0, 0, 5]
  // at a time that depends on d through h(d). Over the band d in [3, 5] those times bracket
  // 49.6 s. (The notes' "3.75 m at 49.6 s" is 3.825 m for d = 3 and 3.763 m for d = 4.)
  const FigureEightReference ref;
  auto crossing = [&](double d) {
    const double h = std::sqrt(16.0 - d * d / 4.0);
    for (int k = 40000; k < 60000; ++k) {
      const double t = 1e-3 * k;
      if ((ref.sample(t).p_m + Vector3(0, 0, 2.0 * h / 3.0) - Vector3(0, 0, 5)).norm() < r) return t;
    }
    return -1.0;
  };
  const double t_d3 = crossing(3.0), t_d5 = crossing(5.0);
  ::testing::Test::RecordProperty("centre_enters_radius_d3_s", std::to_string(t_d3));
  ::testing::Test::RecordProperty("centre_enters_radius_d5_s", std::to_string(t_d5));
  EXPECT_GT(t_d3, 49.6);
  EXPECT_LT(t_d5, 49.6);
}

}  // namespace
}  // namespace tandem::test
