// Finite-difference checks of every Jacobian and A term of Section 3, at hundreds of random
// configurations (central differences, eps = 1e-6).
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace tandem::test {
namespace {

constexpr int kConfigs = 400;
const GeometryLimits kLim{};

// Tolerance of a central difference with eps = 1e-6 on functions with O(1) curvature.
constexpr double kFdTol = 2e-6;

double d_of(const Vector8& q) { return (q.segment<3>(0) - q.segment<3>(4)).norm(); }
double gamma1_of(const Vector8& q) { return std::asin((q(kZ2) - q(kZ1)) / d_of(q)); }  // paper's definition
double gamma2_of(const Vector8& q) { return std::atan2(q(kY2) - q(kY1), q(kX2) - q(kX1)); }  // erratum 4

TEST(Jacobians, FormationRowsMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng);
    const FormationVariables fv = formation_variables(q, kLim);
    ASSERT_FALSE(fv.vertical_stack || fv.coincident || fv.stretch_limited) << c;
    EXPECT_NEAR(fv.d_m, d_of(q), 1e-12);
    EXPECT_NEAR(fv.gamma1_rad, gamma1_of(q), 1e-12);
    EXPECT_NEAR(fv.gamma2_rad, gamma2_of(q), 1e-15);
    const Row8 fd_d = fd_gradient(d_of, q), fd_g1 = fd_gradient(gamma1_of, q), fd_g2 = fd_gradient(gamma2_of, q);
    EXPECT_LT((fv.J_d - fd_d).norm(), kFdTol) << "J_d, config " << c;
    EXPECT_LT((fv.J_gamma1 - fd_g1).norm(), kFdTol * (1.0 + fd_g1.norm())) << "J_gamma1, config " << c;
    EXPECT_LT((fv.J_gamma2 - fd_g2).norm(), kFdTol * (1.0 + fd_g2.norm())) << "J_gamma2, config " << c;
  }
}

TEST(Jacobians, RowsEqualThePrintedExpressions) {
  // The core writes eq. (2) and (3) in a form without 0/0 at rho_xy = 0; away from that point
  // it must equal the paper's printed expressions.
  std::mt19937_64 rng(12);
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng);
    const FormationVariables fv = formation_variables(q, kLim);
    const double x1 = q(kX1), y1 = q(kY1), z1 = q(kZ1), x2 = q(kX2), y2 = q(kY2), z2 = q(kZ2);
    const double d = d_of(q);
    Row8 Jd;
    Jd << x1 - x2, y1 - y2, z1 - z2, 0, x2 - x1, y2 - y1, z2 - z1, 0;
    Jd /= d;
    const double root = std::sqrt(d * d - (z2 - z1) * (z2 - z1));
    Row8 e;
    e << 0, 0, -1, 0, 0, 0, 1, 0;
    const Row8 Jg1 = e / root + (z1 - z2) / (d * root) * Jd;
    const double r2 = (x2 - x1) * (x2 - x1) + (y2 - y1) * (y2 - y1);
    Row8 Jg2;
    Jg2 << y2 - y1, x1 - x2, 0, 0, y1 - y2, x2 - x1, 0, 0;
    Jg2 /= r2;
    EXPECT_LT((fv.J_d - Jd).norm(), 1e-14);
    EXPECT_LT((fv.J_gamma1 - Jg1).norm(), 1e-12 * (1.0 + Jg1.norm()));
    EXPECT_LT((fv.J_gamma2 - Jg2).norm(), 1e-12 * (1.0 + Jg2.norm()));
  }
}

TEST(Jacobians, PayloadJacobianIsTheDerivativeOfEq4) {
  // J_l (eq. 5 with erratum 1) against a finite difference of eq. (4) at fixed alpha.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> alpha_dist(-1.2, 1.2);
  double worst = 0.0;
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng);
    const double alpha = alpha_dist(rng);
    const FormationVariables fv = formation_variables(q, kLim);
    const PayloadModel pm = payload_model(q, fv, alpha, 0.0);
    EXPECT_LT((pm.xi_l_m - eq4_payload(q, alpha)).norm(), 1e-12);
    Eigen::Matrix<double, 3, 8> fd;
    for (int k = 0; k < 8; ++k) fd.col(k) = fd_column([&](const Vector8& x) { return eq4_payload(x, alpha); }, q, k);
    const double err = (pm.J_l - fd).norm() / (1.0 + fd.norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-5) << "J_l, config " << c;
  }
  RecordProperty("worst_relative_error_J_l", std::to_string(worst));
}

TEST(Jacobians, SwingTermIsTheAlphaDerivativeOfEq4) {
  // A_l = h [c_a s_g2, -c_a c_g2, s_a] alpha_dot = d(eq. 4)/d alpha * alpha_dot.
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> alpha_dist(-1.2, 1.2), rate(-2.0, 2.0);
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng);
    const double alpha = alpha_dist(rng), alpha_dot = rate(rng);
    const PayloadModel pm = payload_model(q, formation_variables(q, kLim), alpha, alpha_dot);
    const double eps = 1e-6;
    const Vector3 fd = (eq4_payload(q, alpha + eps) - eq4_payload(q, alpha - eps)) / (2.0 * eps);
    EXPECT_LT((pm.A_l_m_s - fd * alpha_dot).norm(), 1e-6) << c;
  }
}

TEST(Jacobians, Eq5VelocityAlongATrajectory) {
  // Whole eq. (5): d/dt eq4(q + t q_dot, alpha + t alpha_dot) = J_l q_dot + A_l.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> alpha_dist(-1.0, 1.0), rate(-2.0, 2.0);
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng), q_dot = random_rate(rng);
    const double alpha = alpha_dist(rng), alpha_dot = rate(rng);
    const PayloadModel pm = payload_model(q, formation_variables(q, kLim), alpha, alpha_dot);
    const double eps = 1e-6;
    const Vector3 fd =
        (eq4_payload(q + eps * q_dot, alpha + eps * alpha_dot) - eq4_payload(q - eps * q_dot, alpha - eps * alpha_dot)) /
        (2.0 * eps);
    EXPECT_LT((pm.J_l * q_dot + pm.A_l_m_s - fd).norm(), 1e-5 * (1.0 + fd.norm())) << c;
  }
}

TEST(Jacobians, SwingAngleRoundTripAndRate) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> alpha_dist(-3.0, 3.0), rate(-2.0, 2.0), off(-2.0, 2.0);
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng), q_dot = random_rate(rng);
    const FormationVariables fv = formation_variables(q, kLim);
    // Round trip: a payload placed by eq. (4) with alpha gives alpha back.
    const double alpha = alpha_dist(rng);
    const SwingMeasurement back = measure_swing(q, q_dot, eq4_payload(q, alpha), Vector3::Zero(), fv, kLim);
    EXPECT_NEAR(wrap_angle(back.alpha_rad - alpha), 0.0, 1e-12) << c;
    // Rate: the measured payload may be anywhere (cable model), moving with any velocity.
    const Vector3 p0 = eq4_payload(q, alpha) + Vector3(off(rng), off(rng), off(rng)) * 0.3;
    const Vector3 v0(rate(rng), rate(rng), rate(rng));
    auto alpha_at = [&](double t) {
      const Vector8 qt = q + t * q_dot;
      return measure_swing(qt, q_dot, p0 + t * v0, v0, formation_variables(qt, kLim), kLim).alpha_rad;
    };
    const double eps = 1e-6;
    const double fd = wrap_angle(alpha_at(eps) - alpha_at(-eps)) / (2.0 * eps);
    const SwingMeasurement sw = measure_swing(q, q_dot, p0, v0, fv, kLim);
    ASSERT_FALSE(sw.undefined);
    EXPECT_NEAR(sw.alpha_rate_rad_s, fd, 1e-5 * (1.0 + std::abs(fd))) << c;
  }
}

// V and its Jacobian / A term through the controller itself (task 1 as assembled in tick()).
struct PotentialProbe {
  FormationController ctrl;
  explicit PotentialProbe(const ControllerParams& p) : ctrl(p) {}
  ControllerTelemetry run(const ControllerInput& in, TaskSet* ts = nullptr) { return ctrl.tick(in, ts).telemetry; }
};

std::vector<ObstacleInput> obstacles_near(const Vector8& q, double alpha, std::mt19937_64& rng, int count) {
  const Vector3 xi_c = (q.segment<3>(0) + q.segment<3>(4) + eq4_payload(q, alpha)) / 3.0;
  std::uniform_real_distribution<double> off(-1.4, 1.4), vel(-1.0, 1.0);
  std::vector<ObstacleInput> obs(static_cast<std::size_t>(count));
  for (auto& o : obs) {
    o.p_world_m = xi_c + Vector3(off(rng), off(rng), off(rng));
    o.v_world_m_s = Vector3(vel(rng), vel(rng), vel(rng));
  }
  return obs;
}

void check_potential_jacobian(int n_exponent, uint64_t seed) {
  ControllerParams p;
  p.potential_n = n_exponent;
  p.potential_a_x = 2.0;
  p.potential_a_y = 3.0;
  p.potential_a_z = 1.5;
  PotentialProbe probe(p);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> alpha_dist(-0.8, 0.8), rate(-1.5, 1.5);
  int checked = 0;
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng, 1.0, 7.0);
    const double alpha = alpha_dist(rng), alpha_dot = rate(rng);
    const auto obs = obstacles_near(q, alpha, rng, 1 + c % 3);
    ControllerInput in = eq4_input(q, Vector8::Zero(), alpha, alpha_dot);
    in.obstacles = obs;
    TaskSet ts;
    const ControllerTelemetry tm = probe.run(in, &ts);
    if (tm.active_obstacles != obs.size()) continue;  // keep every obstacle active under the FD
    if (tm.potential_max_Vi < 1e-2) continue;
    // J_V: V(q) with the payload on eq. (4), alpha fixed.
    auto V_of_q = [&](const Vector8& x) {
      ControllerInput i2 = eq4_input(x, Vector8::Zero(), alpha, 0.0);
      i2.obstacles = obs;
      return probe.run(i2).potential_V;
    };
    const Row8 fd = fd_gradient(V_of_q, q);
    EXPECT_LT((ts.J1 - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "J_V, n=" << n_exponent << ", config " << c;
    // A_V: dV/dt at fixed q, with alpha(t) = alpha + t alpha_dot and the obstacles moving.
    auto V_of_t = [&](double t) {
      std::vector<ObstacleInput> moved = obs;
      for (auto& o : moved) o.p_world_m += t * o.v_world_m_s;
      ControllerInput i2 = eq4_input(q, Vector8::Zero(), alpha + t * alpha_dot, 0.0);
      i2.obstacles = moved;
      return probe.run(i2).potential_V;
    };
    const double eps = 1e-6;
    const double fd_t = (V_of_t(eps) - V_of_t(-eps)) / (2.0 * eps);
    EXPECT_NEAR(tm.A_V, fd_t, 1e-6 * (1.0 + std::abs(fd_t))) << "A_V, n=" << n_exponent << ", config " << c;
    ++checked;
  }
  EXPECT_GT(checked, 100) << "too few configurations with every obstacle active";
  ::testing::Test::RecordProperty("configs_checked_n" + std::to_string(n_exponent), checked);
}

TEST(Jacobians, PotentialJacobianAndATermN2) { check_potential_jacobian(2, 21); }
TEST(Jacobians, PotentialJacobianAndATermN4) { check_potential_jacobian(4, 22); }

TEST(Jacobians, TaskJacobiansAreAssembledFromTheRows) {
  // J2 = [J_d; J_gamma1; J_l,z], J3 = [J_l,x; J_l,y], J4 = [J_gamma2; e4; e8] (erratum 2).
  std::mt19937_64 rng(23);
  FormationController ctrl(ControllerParams::section6());
  for (int c = 0; c < 100; ++c) {
    const Vector8 q = random_q(rng);
    const double alpha = 0.3 * std::sin(c);
    ControllerInput in = eq4_input(q, Vector8::Zero(), alpha, 0.0);
    TaskSet ts;
    ctrl.tick(in, &ts);
    const FormationVariables fv = formation_variables(q, kLim);
    const PayloadModel pm = payload_model(q, fv, alpha, 0.0);
    EXPECT_LT((ts.J2.row(0) - fv.J_d).norm(), 1e-15);
    EXPECT_LT((ts.J2.row(1) - fv.J_gamma1).norm(), 1e-15);
    EXPECT_LT((ts.J2.row(2) - pm.J_l.row(2)).norm(), 1e-9);
    EXPECT_LT((ts.J3 - pm.J_l.topRows<2>()).norm(), 1e-9);
    Row8 e4 = Row8::Zero(), e8 = Row8::Zero();
    e4(kPsi1) = 1.0;
    e8(kPsi2) = 1.0;
    EXPECT_EQ(ts.J4.row(1), e4);
    EXPECT_EQ(ts.J4.row(2), e8);
    EXPECT_LT((ts.J4.row(0) - fv.J_gamma2).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace tandem::test
