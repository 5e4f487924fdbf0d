// Swing: the payload swinging about the segment axis (the line through the two fixed joints)
// must have the period of the equivalent pendulum within 2 %.
//
// Equivalent pendulum: the hanging V rotating rigidly about the joint axis is a compound
// pendulum. With r_i the distance of mass i from the axis at equilibrium,
//   T = 2 pi sqrt( sum m_i r_i^2 / (g sum m_i r_i) ).
// The payload alone on massless cables would give T_0 = 2 pi sqrt(d / g), d its distance
// from the axis; the cables' own mass (0.499 kg against 1.5 kg, spread along the V) shortens
// the period, and the test prints by how much. Run without air friction and drag (they
// would shift the damped period by ~1 %); the springs' internal friction stays on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

TEST(CableSwing, PeriodMatchesEquivalentCompoundPendulum) {
  CableModel model(table1_no_air());
  const CableParams& p = model.params();
  const Eigen::Vector3d j0(2.0, 0.0, 6.0), j1(-2.0, 0.0, 6.0);
  const CableState eq = hanging_equilibrium(model, {j0, j1});

  // Equivalent pendulum from the equilibrium geometry.
  const Eigen::Vector3d axis_point = j0;
  const Eigen::Vector3d axis = (j1 - j0).normalized();
  double inertia = 0.0, moment = 0.0;
  for (int i = 0; i < eq.mass_count(); ++i) {
    const Eigen::Vector3d r = eq.p_world_m(i) - axis_point;
    const double dist = (r - r.dot(axis) * axis).norm();
    inertia += model.mass_kg(i) * dist * dist;
    moment += model.mass_kg(i) * dist;
  }
  const double two_pi = 2.0 * std::acos(-1.0);
  const double t_compound = two_pi * std::sqrt(inertia / (p.gravity_m_s2 * moment));
  const Eigen::Vector3d rp = eq.p_world_m(eq.payload_index()) - axis_point;
  const double d = (rp - rp.dot(axis) * axis).norm();
  const double t_point = two_pi * std::sqrt(d / p.gravity_m_s2);

  // Rotate the equilibrium rigidly about the joint axis (spring lengths unchanged) by 0.1 rad;
  // the finite-amplitude correction (1 + theta^2/16) is 0.06 %.
  const double theta0 = 0.1;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(theta0, axis).toRotationMatrix();
  CableState s = eq;
  for (int i = 0; i < s.mass_count(); ++i) s.p_world_m(i) = axis_point + rot * (eq.p_world_m(i) - axis_point);

  const JointStates js = fixed_joints(j0, j1);
  const WindField calm;
  // Upward zero crossings of the payload's sideways coordinate (y), linearly interpolated.
  std::vector<double> crossings_s;
  double y_prev = s.p_world_m(s.payload_index()).y();
  const int steps = 32000;
  for (int k = 0; k < steps; ++k) {
    model.step(s, js, calm, k * kDtNs, kDtNs);
    const double y = s.p_world_m(s.payload_index()).y();
    if (y_prev < 0.0 && y >= 0.0) crossings_s.push_back((k + y_prev / (y_prev - y)) * 1e-3);
    y_prev = y;
  }
  ASSERT_GE(crossings_s.size(), 5u);
  const double t_sim = (crossings_s.back() - crossings_s.front()) / double(crossings_s.size() - 1);
  std::printf("[swing] simulated period %.5f s over %zu cycles; compound pendulum %.5f s (error %+.3f %%); "
              "payload-only pendulum (d = %.4f m) %.5f s; cable mass effect on the period %+.2f %%\n",
              t_sim, crossings_s.size() - 1, t_compound, 100.0 * (t_sim / t_compound - 1.0), d, t_point,
              100.0 * (t_compound / t_point - 1.0));
  EXPECT_NEAR(t_sim, t_compound, 0.02 * t_compound);
}

}  // namespace
}  // namespace tandem::cable::test
