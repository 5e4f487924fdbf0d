// Degenerate configurations give finite outputs and name themselves in the flags; bad input
// is rejected with the field named, and leaves the state untouched.
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace tandem::test {
namespace {

ControllerInput hanging_input(const Vector8& q) {
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  // With d >= 2l eq. (4) has no payload; put it below the midpoint.
  if (!in.payload_p_world_m.allFinite()) {
    in.payload_p_world_m = 0.5 * (q.segment<3>(0) + q.segment<3>(4)) - Vector3(0, 0, 0.5);
    in.payload_v_world_m_s.setZero();
    in.reference.p_m = in.payload_p_world_m + Vector3(0.3, -0.2, 0.1);
  }
  return in;
}

void expect_finite(const ControllerOutput& out, const char* what) {
  EXPECT_TRUE(out.v_c.allFinite()) << what << ": v_c " << out.v_c.transpose();
  EXPECT_TRUE(telemetry_finite(out.telemetry)) << what;
}

TEST(Degenerate, VehiclesStackedVertically) {
  FormationController ctrl(ControllerParams::section6());
  for (double dx : {0.0, 1e-12, 1e-6, 0.01}) {
    for (double dz : {3.0, -3.0, 7.0}) {
      Vector8 q;
      q << 1.0, 2.0, 10.0, 0.3, 1.0 + dx, 2.0, 10.0 + dz, -0.2;
      ControllerInput in = hanging_input(q);
      in.payload_p_world_m = Vector3(1.0, 2.0, std::min(q(2), q(6)) - 4.0);  // hanging from the lower one
      const ControllerOutput out = ctrl.tick(in);
      expect_finite(out, "vertical stack");
      EXPECT_TRUE(out.telemetry.flags & kFlagVerticalStack) << dx << " " << dz;
      EXPECT_NEAR(std::abs(out.telemetry.gamma1_rad), std::numbers::pi / 2, 0.01);
      // Bounded command (the tanh laws bound every task command).
      EXPECT_LT(out.v_c.norm(), 50.0) << describe_flags(out.telemetry.flags);
    }
  }
}

TEST(Degenerate, DistanceNearAndBeyondTwiceTheCableLength) {
  FormationController ctrl(ControllerParams::section6());
  for (double d : {7.9, 7.99, 7.9999, 8.0, 8.5, 20.0}) {
    Vector8 q;
    q << d / 2, 0.0, 10.0, 0.0, -d / 2, 0.0, 10.0, 0.0;
    const ControllerOutput out = ctrl.tick(hanging_input(q));
    expect_finite(out, "d near 2l");
    EXPECT_GE(out.telemetry.h_m, ControllerParams::section6().h_min_m * (1 - 1e-12)) << d;
    const bool expect_flag = d > 2.0 * std::sqrt(16.0 - 0.01);
    EXPECT_EQ(bool(out.telemetry.flags & kFlagStretchLimit), expect_flag) << d;
    // d > d_M: the distance row pulls the vehicles together.
    EXPECT_LT(out.telemetry.d_tilde_m_s, 0.0);
  }
}

TEST(Degenerate, DistanceBelowHalfAMetreAndCoincident) {
  FormationController ctrl(ControllerParams::section6());
  for (double d : {0.49, 0.1, 1e-6, 1e-10, 0.0}) {
    Vector8 q;
    q << d / 2, 0.0, 10.0, 0.0, -d / 2, 0.0, 10.0, 0.0;
    const ControllerOutput out = ctrl.tick(hanging_input(q));
    expect_finite(out, "d small");
    EXPECT_TRUE(out.telemetry.flags & kFlagDistanceSmall) << d;
    EXPECT_EQ(bool(out.telemetry.flags & kFlagVehiclesCoincident), d < 1e-9) << d;
    // The distance row pushes the vehicles apart at the tanh limit.
    EXPECT_GT(out.telemetry.d_tilde_m_s, 0.0);
  }
}

TEST(Degenerate, ZeroReferenceVelocityHoldsTheHeadings) {
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.4, -2.0, 0.0, 8.0, -0.3;
  ControllerInput in = hanging_input(q);
  in.reference.v_m_s.setZero();
  in.reference.a_m_s2.setZero();
  // Before any defined reference: the current orientation is latched, so no rotation.
  ControllerOutput out = ctrl.tick(in);
  expect_finite(out, "zero reference velocity");
  EXPECT_TRUE(out.telemetry.flags & kFlagReferenceHeadingHeld);
  EXPECT_EQ(out.telemetry.gamma2_error_rad, 0.0);
  EXPECT_EQ(out.telemetry.psi_error_rad[0], 0.0);
  EXPECT_EQ(out.telemetry.psi_error_rad[1], 0.0);
  EXPECT_EQ(out.v_c(kPsi1), 0.0);
  EXPECT_EQ(out.v_c(kPsi2), 0.0);
  // A defined reference (moving +y), then rest again: the last defined references are held.
  in.reference.v_m_s = Vector3(0.0, 0.5, 0.0);
  out = ctrl.tick(in);
  EXPECT_FALSE(out.telemetry.flags & kFlagReferenceHeadingHeld);
  const double g2_ref = out.telemetry.gamma2_ref_rad;
  EXPECT_NEAR(g2_ref, -std::numbers::pi / 2, 1e-15);  // +y motion, vehicle 1 ahead: 1->2 points -y
  in.reference.v_m_s.setZero();
  out = ctrl.tick(in);
  EXPECT_TRUE(out.telemetry.flags & kFlagReferenceHeadingHeld);
  EXPECT_EQ(out.telemetry.gamma2_ref_rad, g2_ref);
  EXPECT_EQ(out.telemetry.psi_ref_rad[0], std::numbers::pi / 2);
}

TEST(Degenerate, FiveHundredWallPoints) {
  // A wall of 500 points (25 x 20 grid, 0.4 m spacing) in front of the formation.
  ControllerParams p = ControllerParams::section6();
  FormationController ctrl(p);
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = hanging_input(q);
  const Vector3 xi_c = (q.segment<3>(0) + q.segment<3>(4) + in.payload_p_world_m) / 3.0;
  std::vector<ObstacleInput> wall;
  for (int i = 0; i < 25; ++i)
    for (int k = 0; k < 20; ++k) {
      ObstacleInput o;
      o.p_world_m = Vector3(xi_c.x() + 3.0, -5.0 + 0.4 * i, xi_c.z() - 4.0 + 0.4 * k);
      wall.push_back(o);
    }
  ASSERT_EQ(wall.size(), 500u);
  in.obstacles = wall;
  const ControllerOutput out = ctrl.tick(in);
  expect_finite(out, "500 obstacles");
  EXPECT_GT(out.telemetry.active_obstacles, 10u);
  EXPECT_LT(out.telemetry.active_obstacles, 500u);
  EXPECT_EQ(out.telemetry.task_rank[0], 1);
  // Per-obstacle flags agree with a direct evaluation of eq. (6) against varsigma.
  const auto flags = ctrl.active_obstacle_flags();
  ASSERT_EQ(flags.size(), 500u);
  uint32_t count = 0;
  for (std::size_t i = 0; i < wall.size(); ++i) {
    const bool active = raw_potential(xi_c, wall[i].p_world_m, PotentialShape{}) >= p.varsigma;
    EXPECT_EQ(bool(flags[i]), active) << i;
    count += active;
  }
  EXPECT_EQ(count, out.telemetry.active_obstacles);
  // The wall is in +x: task 1 pushes the formation centre away from it.
  EXPECT_LT(out.telemetry.v_task[0](kX1) + out.telemetry.v_task[0](kX2), 0.0);
}

TEST(Degenerate, ObstacleAtTheFormationCentre) {
  // V_i = 1 with a zero gradient: J1 = 0 although the obstacle is active.
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = hanging_input(q);
  std::vector<ObstacleInput> o(1);
  o[0].p_world_m = (q.segment<3>(0) + q.segment<3>(4) + in.payload_p_world_m) / 3.0;
  in.obstacles = o;
  const ControllerOutput out = ctrl.tick(in);
  expect_finite(out, "obstacle at centre");
  EXPECT_EQ(out.telemetry.potential_V, 1.0);
  EXPECT_TRUE(out.telemetry.flags & kFlagObstacleGradientZero);
  EXPECT_EQ(out.telemetry.task_rank[0], 0);
}

TEST(Degenerate, PayloadOnTheVehicleAxisAndSlackCables) {
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = hanging_input(q);
  in.payload_p_world_m = Vector3(0.0, 0.0, 8.0);  // at the midpoint: alpha undefined
  in.payload_v_world_m_s = Vector3(0.3, 0.2, -1.0);
  in.f1_n = in.f2_n = 0.0;  // slack cables
  const ControllerOutput out = ctrl.tick(in);
  expect_finite(out, "payload on the axis");
  EXPECT_TRUE(out.telemetry.flags & kFlagSwingUndefined);
  EXPECT_EQ(out.telemetry.alpha_rate_rad_s, 0.0);
  EXPECT_EQ(out.telemetry.gamma1_rate_cmd_rad_s, 0.0);  // no force imbalance, no gamma1 command
}

TEST(Degenerate, RandomFiniteInputsGiveFiniteOutputs) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> wide(-50.0, 50.0), unit(0.0, 1.0);
  for (auto mode : {Combination::kNested, Combination::kStrictAugmented}) {
    ControllerParams p;
    p.combination = mode;
    FormationController ctrl(p);
    for (int c = 0; c < 2000; ++c) {
      ControllerInput in;
      for (int i = 0; i < 8; ++i) in.q(i) = wide(rng);
      // A quarter of the cases with the vehicles very close, stacked or coincident.
      if (c % 4 == 1) in.q.segment<3>(4) = in.q.segment<3>(0) + Vector3(0, 0, wide(rng) * 0.1);
      if (c % 4 == 2) in.q.segment<3>(4) = in.q.segment<3>(0) + Vector3(1e-7 * unit(rng), 0, 0);
      for (int i = 0; i < 8; ++i) in.q_dot(i) = wide(rng) * 0.1;
      in.payload_p_world_m = Vector3(wide(rng), wide(rng), wide(rng));
      if (c % 4 == 3) in.payload_p_world_m = 0.5 * (in.q.segment<3>(0) + in.q.segment<3>(4));
      in.payload_v_world_m_s = Vector3(wide(rng), wide(rng), wide(rng)) * 0.1;
      in.f1_n = 30.0 * unit(rng);
      in.f2_n = 30.0 * unit(rng);
      in.reference.p_m = Vector3(wide(rng), wide(rng), wide(rng));
      in.reference.v_m_s = c % 5 == 0 ? Vector3(Vector3::Zero()) : Vector3(Vector3(wide(rng), wide(rng), wide(rng)) * 0.05);
      in.reference.a_m_s2 = Vector3(wide(rng), wide(rng), wide(rng)) * 0.01;
      in.reference.j_m_s3 = Vector3(wide(rng), wide(rng), wide(rng)) * 0.01;
      in.reference.rho = 0.05 + 0.9 * unit(rng);
      std::vector<ObstacleInput> obs(static_cast<std::size_t>(c % 4));
      const Vector3 xi_c = (in.q.segment<3>(0) + in.q.segment<3>(4) + in.payload_p_world_m) / 3.0;
      for (auto& o : obs) {
        o.p_world_m = xi_c + Vector3(wide(rng), wide(rng), wide(rng)) * 0.04;
        o.v_world_m_s = Vector3(wide(rng), wide(rng), wide(rng)) * 0.05;
      }
      in.obstacles = obs;
      const ControllerOutput out = ctrl.tick(in);
      ASSERT_TRUE(out.v_c.allFinite()) << "case " << c << " " << describe_flags(out.telemetry.flags);
      ASSERT_TRUE(telemetry_finite(out.telemetry)) << "case " << c;
    }
  }
}

TEST(Degenerate, BadInputIsRejectedWithTheFieldNamed) {
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  const ControllerInput good = hanging_input(q);
  ctrl.tick(good);
  const std::vector<double> before = ctrl.state_vector();
  auto expect_error = [&](ControllerInput in, const std::string& needle) {
    try {
      ctrl.tick(in);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(ctrl.state_vector(), before) << "state changed by a rejected input: " << needle;
  };
  ControllerInput in = good;
  in.q(3) = std::nan("");
  expect_error(in, "q[3]");
  in = good;
  in.payload_v_world_m_s(2) = INFINITY;
  expect_error(in, "payload_v_world_m_s[2]");
  in = good;
  in.reference.rho = 1.0;
  expect_error(in, "reference.rho");
  in = good;
  in.f2_n = -1.0;
  expect_error(in, "f2_n");
  in = good;
  in.reference.j_m_s3(0) = std::nan("");
  expect_error(in, "reference.j_m_s3[0]");
  std::vector<ObstacleInput> obs(3);
  obs[2].v_world_m_s(1) = std::nan("");
  in = good;
  in.obstacles = obs;
  expect_error(in, "obstacles[2]");
  obs[2].v_world_m_s(1) = 0.0;
  obs[1].varsigma = -0.5;
  in.obstacles = obs;
  expect_error(in, "obstacles[1].varsigma");
  ControllerParams small = ControllerParams::section6();
  small.max_obstacles = 2;
  FormationController ctrl2(small);
  in = good;
  obs[1].varsigma = 0.0;
  in.obstacles = obs;
  EXPECT_THROW(ctrl2.tick(in), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::test
