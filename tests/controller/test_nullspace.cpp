// Null-space properties of the combination (eq. 10, 14, 18), the pseudo-inverse, the conflict
// matrices of Section 4.2, and the task-1 closed-loop identity of Section 4.3.
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace tandem::test {
namespace {

constexpr int kConfigs = 300;

std::vector<ObstacleInput> one_obstacle_near(const ControllerInput& in, std::mt19937_64& rng) {
  const Vector3 xi_c = (in.q.segment<3>(0) + in.q.segment<3>(4) + in.payload_p_world_m) / 3.0;
  std::uniform_real_distribution<double> off(-1.5, 1.5), vel(-1.0, 1.0);
  ObstacleInput o;
  o.p_world_m = xi_c + Vector3(off(rng), off(rng), off(rng));
  o.v_world_m_s = Vector3(vel(rng), vel(rng), vel(rng));
  return {o};
}

template <int R>
void expect_projector(const Matrix8& N, const Eigen::Matrix<double, R, 8>& J, const char* what, int c) {
  const double scale = 1.0 + J.norm();
  EXPECT_LT((J * N).norm(), 1e-12 * scale) << what << " J N, config " << c;
  EXPECT_LT((N * N - N).norm(), 1e-12) << what << " idempotent, config " << c;
  EXPECT_LT((N - N.transpose()).norm(), 1e-13) << what << " symmetric, config " << c;
}

TEST(NullSpace, ProjectorsAnnihilateTheirJacobians) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> alpha_dist(-0.8, 0.8), rate(-1.0, 1.0);
  int with_obstacle = 0;
  for (auto mode : {Combination::kNested, Combination::kStrictAugmented}) {
    ControllerParams p;
    p.combination = mode;
    FormationController ctrl(p);
    for (int c = 0; c < kConfigs; ++c) {
      ControllerInput in = eq4_input(random_q(rng), random_rate(rng), alpha_dist(rng), rate(rng));
      const auto obs = one_obstacle_near(in, rng);
      in.obstacles = obs;
      TaskSet ts;
      const ControllerOutput out = ctrl.tick(in, &ts);
      if (out.telemetry.active_obstacles == 0) continue;
      ++with_obstacle;
      ASSERT_EQ(out.telemetry.task_rank[0], 1);
      expect_projector(ts.N1, ts.J1, "N1", c);
      expect_projector(ts.N2, ts.J2, "N2", c);
      expect_projector(ts.N3, ts.J3, "N3", c);
      // Task 1 is met whatever the lower tasks ask: J1 v_c = u1 (eq. 10).
      EXPECT_NEAR(ts.J1 * out.v_c, ts.u1, 1e-12 * (1.0 + std::abs(ts.u1))) << c;
      if (mode == Combination::kStrictAugmented) {
        Eigen::Matrix<double, 4, 8> J12;
        J12 << ts.J1, ts.J2;
        Eigen::Matrix<double, 6, 8> J123;
        J123 << ts.J1, ts.J2, ts.J3;
        expect_projector(ts.N12, J12, "N12", c);
        expect_projector(ts.N123, J123, "N123", c);
      }
    }
  }
  EXPECT_GT(with_obstacle, 300);
}

TEST(NullSpace, WithoutObstaclesJ1IsZeroAndN1IsTheIdentity) {
  std::mt19937_64 rng(32);
  FormationController ctrl(ControllerParams::section6());
  for (int c = 0; c < kConfigs; ++c) {
    ControllerInput in = eq4_input(random_q(rng), random_rate(rng), 0.2, 0.1);
    // An obstacle far away: present in the list, below its threshold.
    std::vector<ObstacleInput> far(1);
    far[0].p_world_m = in.payload_p_world_m + Vector3(40.0, 0.0, 0.0);
    in.obstacles = far;
    TaskSet ts;
    const ControllerOutput out = ctrl.tick(in, &ts);
    EXPECT_EQ(out.telemetry.active_obstacles, 0u);
    EXPECT_TRUE((ts.J1.array() == 0.0).all());
    EXPECT_TRUE(ts.N1 == Matrix8::Identity()) << "N1 must be exactly I8, config " << c;
    EXPECT_TRUE((out.telemetry.v_task[0].array() == 0.0).all());
    EXPECT_EQ(out.telemetry.potential_V, 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out.telemetry.conflict_norm[static_cast<std::size_t>(k)], 0.0);
    // Task 2 is then exactly met by v_c (eq. 14 with v1 = 0, N1 = I): J2 v_c = u2.
    EXPECT_LT((ts.J2 * out.v_c - ts.u2).norm(), 1e-12 * (1.0 + ts.u2.norm())) << c;
  }
}

TEST(NullSpace, PseudoInverseIsMoorePenroseAndRankAware) {
  std::mt19937_64 rng(33);
  std::normal_distribution<double> g(0.0, 1.0);
  PinvSettings s;
  for (int c = 0; c < 300; ++c) {
    Eigen::Matrix<double, 3, 8> J;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 8; ++k) J(i, k) = g(rng);
    if (c % 3 == 1) J.row(2) = 0.7 * J.row(0) - 1.3 * J.row(1);  // rank 2
    if (c % 3 == 2) J.row(1) = J.row(2) = 2.0 * J.row(0);        // rank 1
    const auto P = pseudo_inverse<3>(J, s);
    const int rank = c % 3 == 0 ? 3 : (c % 3 == 1 ? 2 : 1);
    EXPECT_EQ(P.rank, rank) << c;
    const Eigen::Matrix<double, 8, 3>& X = P.pinv;
    EXPECT_LT((J * X * J - J).norm(), 1e-10 * J.norm()) << c;
    EXPECT_LT((X * J * X - X).norm(), 1e-10 * (1.0 + X.norm())) << c;
    EXPECT_LT(((J * X).transpose() - J * X).norm(), 1e-10) << c;
    EXPECT_LT(((X * J).transpose() - X * J).norm(), 1e-10) << c;
    EXPECT_LT((P.projector - (Matrix8::Identity() - X * J)).norm(), 1e-10) << c;
    EXPECT_TRUE(X.allFinite());
  }
  // Exactly orthogonal rows take the closed-form path; it agrees with the general one.
  for (int c = 0; c < 100; ++c) {
    Eigen::Matrix<double, 3, 8> J = Eigen::Matrix<double, 3, 8>::Zero();
    J(0, 0) = g(rng);
    J(0, 1) = g(rng);
    J(0, 4) = -J(0, 0);
    J(0, 5) = -J(0, 1);
    J(1, 3) = 1.0;
    J(2, 7) = c % 10 == 0 ? 1e-13 : 1.0;  // every tenth: a row below the tolerance
    const auto P = pseudo_inverse<3>(J, s);
    Eigen::Matrix<double, 3, 8> Jp = J;
    Jp(2, 6) = 1e-300;  // breaks exact orthogonality by nothing measurable: general path
    const auto Q = pseudo_inverse<3>(Jp, s);
    EXPECT_EQ(P.rank, c % 10 == 0 ? 2 : 3);
    EXPECT_EQ(P.rank, Q.rank);
    EXPECT_LT((P.pinv - Q.pinv).norm(), 1e-12 * (1.0 + Q.pinv.norm())) << c;
    EXPECT_LT((P.projector - Q.projector).norm(), 1e-12) << c;
    EXPECT_LT((J * P.pinv * J - J).norm(), 1e-12 * J.norm());
  }
  // Zero matrix: pinv 0, projector I, no SVD of a singular J J^T anywhere.
  const auto Z = pseudo_inverse<3>(Eigen::Matrix<double, 3, 8>::Zero(), s);
  EXPECT_EQ(Z.rank, 0);
  EXPECT_TRUE(Z.projector == Matrix8::Identity());
  EXPECT_TRUE((Z.pinv.array() == 0.0).all());
  // A row below the tolerance counts as zero.
  Row8 tiny = Row8::Constant(1e-12);
  EXPECT_EQ(pseudo_inverse<1>(tiny, s).rank, 0);
  // Damped least squares: sigma / (sigma^2 + lambda^2), bounded by 1 / (2 lambda).
  PinvSettings damped;
  damped.damping = 0.1;
  Row8 small = Row8::Zero();
  small(0) = 1e-3;
  const auto D = pseudo_inverse<1>(small, damped);
  EXPECT_NEAR(D.pinv(0, 0), 1e-3 / (1e-6 + 1e-2), 1e-15);
  EXPECT_LE(D.pinv.norm(), 1.0 / (2.0 * 0.1));
}

TEST(NullSpace, Task1ClosedLoopIdentityOfSection43) {
  // With an ideal vehicle q_dot = v_c - v_tilde, V_dot = J1 q_dot + A_V = -k_V V - J1 v_tilde.
  // V_dot is measured by a central difference of V along the motion of the vehicles, the swing
  // and the (moving) obstacle, with the payload on eq. (4).
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> alpha_dist(-0.6, 0.6), rate(-1.0, 1.0);
  const ControllerParams p = ControllerParams::section6();
  FormationController ctrl(p), probe(p);
  int checked = 0;
  for (int c = 0; c < kConfigs; ++c) {
    const Vector8 q = random_q(rng, 2.5, 6.0);
    const double alpha = alpha_dist(rng), alpha_dot = rate(rng);
    ControllerInput in = eq4_input(q, Vector8::Zero(), alpha, alpha_dot);
    const auto obs = one_obstacle_near(in, rng);
    in.obstacles = obs;
    TaskSet ts;
    const ControllerOutput out = ctrl.tick(in, &ts);
    if (out.telemetry.active_obstacles != 1 || out.telemetry.potential_V < 5e-3) continue;
    const Vector8 v_tilde = (c % 2 == 0) ? Vector8::Zero() : random_rate(rng, 0.5);
    const Vector8 q_dot = out.v_c - v_tilde;
    auto V_at = [&](double t) {
      std::vector<ObstacleInput> moved = obs;
      moved[0].p_world_m += t * moved[0].v_world_m_s;
      ControllerInput i2 = eq4_input(q + t * q_dot, Vector8::Zero(), alpha + t * alpha_dot, 0.0);
      i2.obstacles = moved;
      return probe.tick(i2).telemetry.potential_V;
    };
    const double eps = 1e-6;
    const double V_dot = (V_at(eps) - V_at(-eps)) / (2.0 * eps);
    const double V = out.telemetry.potential_V;
    const double predicted = -p.k_V * V - ts.J1 * v_tilde;
    EXPECT_NEAR(V_dot, predicted, 1e-7 + 1e-6 * std::abs(predicted)) << c;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(NullSpace, ConflictMatricesHaveTheZeroPatternOfSection42) {
  // C_ij = J_j J_i^+. Structural zeros that hold for every configuration:
  //   C_12 row 2 (gamma1 vs task 1), C_14 rows 2-3 (headings), C_24 = 0, C_34 rows 2-3.
  // C_12 row 1 is not zero with an obstacle (controller-notes: J_V has a J_d part through h(d)).
  // C_23 = 0 holds only at alpha = 0; the paper's "C_23 = 0" is that special case.
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> alpha_dist(-0.8, 0.8);
  FormationController ctrl(ControllerParams::section6());
  int row1_nonzero = 0, c23_nonzero = 0, n_obs = 0;
  for (int c = 0; c < kConfigs; ++c) {
    const double alpha = c % 2 == 0 ? 0.0 : alpha_dist(rng);
    ControllerInput in = eq4_input(random_q(rng), Vector8::Zero(), alpha, 0.0);
    const auto obs = one_obstacle_near(in, rng);
    in.obstacles = obs;
    TaskSet ts;
    const ControllerOutput out = ctrl.tick(in, &ts);
    const auto P1 = pseudo_inverse<1>(ts.J1, PinvSettings{});
    const auto P2 = pseudo_inverse<3>(ts.J2, PinvSettings{});
    const auto P3 = pseudo_inverse<2>(ts.J3, PinvSettings{});
    const Eigen::Vector3d C12 = ts.J2 * P1.pinv;
    const Eigen::Vector3d C14 = ts.J4 * P1.pinv;
    const Eigen::Matrix3d C24 = ts.J4 * P2.pinv;
    const Eigen::Matrix<double, 3, 2> C34 = ts.J4 * P3.pinv;
    const Eigen::Matrix<double, 2, 3> C23 = ts.J3 * P2.pinv;
    EXPECT_LT(std::abs(C12(1)), 1e-12 * (1.0 + C12.norm())) << c;
    EXPECT_LT(C14.tail<2>().norm(), 1e-15) << c;
    EXPECT_LT(C24.norm(), 1e-12) << c;
    EXPECT_LT(C34.bottomRows<2>().norm(), 1e-15) << c;
    if (alpha == 0.0) {
      EXPECT_LT(C23.norm(), 1e-12) << c;
    }
    if (alpha != 0.0 && C23.norm() > 1e-3) ++c23_nonzero;
    if (out.telemetry.active_obstacles > 0) {
      ++n_obs;
      if (std::abs(C12(0)) > 1e-6 * C12.norm()) ++row1_nonzero;
      // Telemetry carries the same norms.
      EXPECT_NEAR(out.telemetry.conflict_norm[0], C12.norm(), 1e-12 * (1.0 + C12.norm()));
    }
    EXPECT_NEAR(out.telemetry.conflict_norm[5], C34.norm(), 1e-12 * (1.0 + C34.norm()));
  }
  EXPECT_GT(n_obs, 100);
  EXPECT_GT(row1_nonzero, n_obs / 2);
  EXPECT_GT(c23_nonzero, 100);
}

TEST(NullSpace, StrictVariantNeverDisturbsHigherTasks) {
  // With an obstacle active, the strict variant keeps J1 v = u1, and tasks 3-4 never change
  // J2 v (they act in N([J1; J2])). The nested form does not have the second property.
  std::mt19937_64 rng(36);
  ControllerParams ps;
  ps.combination = Combination::kStrictAugmented;
  FormationController strict(ps);
  int checked = 0;
  for (int c = 0; c < kConfigs; ++c) {
    ControllerInput in = eq4_input(random_q(rng), Vector8::Zero(), 0.3, 0.0);
    const auto obs = one_obstacle_near(in, rng);
    in.obstacles = obs;
    TaskSet ts;
    const ControllerOutput out = strict.tick(in, &ts);
    if (out.telemetry.active_obstacles == 0) continue;
    const auto& vt = out.telemetry.v_task;
    const Vector8 v12 = vt[0] + ts.N1 * vt[1];
    EXPECT_NEAR(ts.J1 * out.v_c, ts.u1, 1e-12 * (1.0 + std::abs(ts.u1)));
    EXPECT_LT((ts.J2 * (out.v_c - v12)).norm(), 1e-11 * (1.0 + out.v_c.norm())) << c;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace tandem::test
