// Ground: the paper's start (vehicles on the ground at z = 0.25 m at [7, 2] and [5, 2],
// joints 0.2 m below their centres of gravity, payload at [6, 2, 0], cables lying slack)
// stays put; the same layout dropped from 0.5 m stops without bouncing away.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

constexpr double kJointBelowCgM = 0.2;  // l_joint (paper Fig. 4)
const Eigen::Vector3d kVehicle0Cg(7.0, 2.0, 0.25), kVehicle1Cg(5.0, 2.0, 0.25);
const Eigen::Vector2d kPayloadXy(6.0, 2.0);

std::array<Eigen::Vector3d, kCableCount> paper_joints(double lift_m) {
  const Eigen::Vector3d down(0.0, 0.0, -kJointBelowCgM), up(0.0, 0.0, lift_m);
  return {kVehicle0Cg + down + up, kVehicle1Cg + down + up};
}

double max_speed_m_s(const CableState& s) {
  double v = 0.0;
  for (int i = 0; i < s.mass_count(); ++i) v = std::max(v, s.v_world_m_s(i).norm());
  return v;
}

TEST(CableGround, PaperStartRestsOnTheGroundAndStaysPut) {
  CableModel model(table1());
  const auto joints = paper_joints(0.0);
  EquilibriumReport rep;
  const CableState start = resting_on_ground(model, joints, kPayloadXy, &rep);
  const JointStates js = fixed_joints(joints[0], joints[1]);

  // The layout is what it claims: every link at rest length, every mass at its ground depth.
  const double rest = model.params().spring_rest_length_m;
  double worst_link = 0.0;
  for (const auto& line : viewing_polylines(start, js))
    for (std::size_t i = 1; i < line.size(); ++i) worst_link = std::max(worst_link, std::abs((line[i] - line[i - 1]).norm() - rest));
  EXPECT_LT(worst_link, 1e-12);
  EXPECT_TRUE(model.payload_on_ground(start));
  EXPECT_NEAR(start.p_world_m(start.payload_index()).x(), 6.0, 1e-12);
  EXPECT_NEAR(start.p_world_m(start.payload_index()).y(), 2.0, 1e-12);

  CableState s = start;
  const WindField calm;
  StepOutputs out;
  for (int k = 0; k < 10000; ++k) out = model.step(s, js, calm, k * kDtNs, kDtNs);
  double moved = 0.0;
  for (int i = 0; i < s.mass_count(); ++i) moved = std::max(moved, (s.p_world_m(i) - start.p_world_m(i)).norm());
  const double payload_moved = (s.p_world_m(s.payload_index()) - start.p_world_m(start.payload_index())).norm();
  std::printf("[ground] rest: initial residual %.3g N, worst link length error %.3g m; after 10 s payload moved %.3g m, "
              "any mass moved %.3g m, max speed %.3g m/s, payload z %.6f m, joint forces %.3g / %.3g N\n",
              rep.max_residual_n, worst_link, payload_moved, moved, max_speed_m_s(s),
              s.p_world_m(s.payload_index()).z(), out.joint_force_at_end[0].norm_n, out.joint_force_at_end[1].norm_n);
  EXPECT_LT(payload_moved, 1e-6);
  EXPECT_LT(moved, 1e-6);
  EXPECT_TRUE(out.payload_on_ground);
}

TEST(CableGround, DroppedFromHalfAMetreStopsWithoutBouncingAway) {
  CableModel model(table1());
  const double drop_m = 0.5;
  const CableState rest = resting_on_ground(model, paper_joints(0.0), kPayloadXy);
  // The whole resting layout half a metre up, joints included (held there), at rest.
  CableState s = rest;
  for (int i = 0; i < s.mass_count(); ++i) s.p_world_m(i).z() += drop_m;
  const auto joints = paper_joints(drop_m);
  const JointStates js = fixed_joints(joints[0], joints[1]);
  const double z_rest = rest.p_world_m(rest.payload_index()).z();
  const double ground = model.params().ground_height_m;

  const WindField calm;
  bool touched = false;
  double apex_after_touch_m = -1.0, max_depth_m = 0.0, t_touch_s = 0.0;
  int bounces = 0;
  bool was_on_ground = false;
  for (int k = 0; k < 8000; ++k) {
    const StepOutputs out = model.step(s, js, calm, k * kDtNs, kDtNs);
    const double z = out.payload.p_world_m.z();
    if (out.payload_on_ground && !touched) {
      touched = true;
      t_touch_s = (k + 1) * 1e-3;
    }
    if (touched) {
      apex_after_touch_m = std::max(apex_after_touch_m, z - ground);
      max_depth_m = std::max(max_depth_m, ground - z);
      if (was_on_ground && !out.payload_on_ground) ++bounces;
    }
    was_on_ground = out.payload_on_ground;
  }
  const Eigen::Vector3d p_end = s.p_world_m(s.payload_index());
  const double drift_xy = (p_end.head<2>() - rest.p_world_m(rest.payload_index()).head<2>()).norm();
  std::printf("[ground] drop %.2f m: touched at %.3f s, max penetration %.4f m, rebound apex %.4f m above ground "
              "(%.1f %% of the drop), %d lift-offs; after 8 s payload z %.6f m (rest %.6f m), xy drift %.4f m, "
              "payload speed %.3g m/s, max speed %.3g m/s\n",
              drop_m, t_touch_s, max_depth_m, apex_after_touch_m, 100.0 * apex_after_touch_m / drop_m, bounces,
              p_end.z(), z_rest, drift_xy, s.v_world_m_s(s.payload_index()).norm(), max_speed_m_s(s));
  ASSERT_TRUE(touched);
  // "Without bouncing away": the rebound rises less than a quarter of the drop height...
  EXPECT_LT(apex_after_touch_m, 0.25 * drop_m);
  // ... and the payload ends at rest on the ground where the rest state puts it.
  EXPECT_NEAR(p_end.z(), z_rest, 1e-3);
  EXPECT_LT(s.v_world_m_s(s.payload_index()).norm(), 1e-3);
  EXPECT_TRUE(model.payload_on_ground(s));
}

}  // namespace
}  // namespace tandem::cable::test
