// Drag: in a 5.5 m/s wind (the paper's), a payload hanging from one fixed point (both joints
// at the same point) settles at the angle that the drag predicts, within 2 %.
//
// Prediction (statics of the discrete chain, independent of the code under test): at rest
// in a uniform wind w every mass feels the horizontal force f = c_air w + 1/2 rho c_d A w^2
// (air friction plus eq. 21 on v_rel = -w) and its weight m g. Each cable carries half the
// payload, so link j carries H_j = (N - j + 1) f_link + f_payload / 2 and
// V_j = (N - j + 1) m_link g + m_payload g / 2; it points along (H_j, -V_j) and has the
// length L + T_j / k. Summing the links gives the payload's position, hence its angle from
// the vertical seen from the joint. The angles of the top link (atan(H_1 / V_1), the joint
// force) and of the last link (atan(f_payload / (m_payload g)), the payload alone) bracket it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

constexpr double kWind_m_s = 5.5;

double angle_from_vertical(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = to - from;
  return std::atan2(d.head<2>().norm(), -d.z());
}

TEST(CableDrag, PayloadSettlesAtThePredictedAngleIn5p5MpsWind) {
  CableModel model(table1());
  const CableParams& p = model.params();
  const DerivedConstants& dc = model.derived();
  const int n = p.masses_per_cable;
  const double g = p.gravity_m_s2;
  const Eigen::Vector3d joint(0.0, 0.0, 8.0);
  const JointStates js = fixed_joints(joint, joint);

  // Prediction.
  const double f_link = p.air_friction_n_s_m * kWind_m_s + dc.link_drag_factor_kg_m * kWind_m_s * kWind_m_s;
  const double f_payload =
      dc.payload_air_friction_n_s_m * kWind_m_s + dc.payload_drag_factor_kg_m * kWind_m_s * kWind_m_s;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // (downwind, up) from the joint
  for (int j = 1; j <= n + 1; ++j) {
    const double h = (n - j + 1) * f_link + 0.5 * f_payload;
    const double v = (n - j + 1) * p.link_mass_kg * g + 0.5 * p.payload_mass_kg * g;
    const double t = std::hypot(h, v);
    at += (p.spring_rest_length_m + t / p.spring_rate_n_m) * Eigen::Vector2d(h / t, -v / t);
  }
  const double angle_predicted = std::atan2(at.x(), -at.y());
  const double angle_top = std::atan2(n * f_link + 0.5 * f_payload, n * p.link_mass_kg * g + 0.5 * p.payload_mass_kg * g);
  const double angle_payload_only = std::atan2(f_payload, p.payload_mass_kg * g);

  // Hang still without wind, then the wind blows along +x from t = 0 on; 30 s to settle.
  CableState s = hanging_equilibrium(model, {joint, joint});
  WindField wind;
  wind.windows.push_back({0, int64_t{1} << 62, Eigen::Vector3d(kWind_m_s, 0.0, 0.0)});
  StepOutputs out;
  for (int k = 0; k < 30000; ++k) out = model.step(s, js, wind, k * kDtNs, kDtNs);
  const Eigen::Vector3d payload = s.p_world_m(s.payload_index());
  const double angle_sim = angle_from_vertical(joint, payload);
  // The joint force direction: the top link's angle.
  const double angle_force_sim = std::atan2(out.joint_force_at_end[0].f_world_n.head<2>().norm(),
                                            -out.joint_force_at_end[0].f_world_n.z());

  // Cross-check: the core's own static solve with the wind.
  EquilibriumOptions opt;
  opt.wind = &wind;
  const CableState solved = hanging_equilibrium(model, {joint, joint}, opt);
  const double angle_solved = angle_from_vertical(joint, solved.p_world_m(solved.payload_index()));

  const double deg = 180.0 / std::acos(-1.0);
  std::printf("[drag] payload angle after 30 s %.4f deg, predicted %.4f deg (error %+.3f %%), core static solve "
              "%.4f deg; top-link angle sim %.4f deg vs %.4f deg; payload-only angle would be %.4f deg; payload "
              "speed %.3g m/s, lateral offset %.3g m\n",
              angle_sim * deg, angle_predicted * deg, 100.0 * (angle_sim / angle_predicted - 1.0), angle_solved * deg,
              angle_force_sim * deg, angle_top * deg, angle_payload_only * deg,
              s.v_world_m_s(s.payload_index()).norm(), std::abs(payload.y()));
  EXPECT_NEAR(angle_sim, angle_predicted, 0.02 * angle_predicted);
  EXPECT_NEAR(angle_force_sim, angle_top, 0.02 * angle_top);
  EXPECT_GT(payload.x(), 0.0);  // downwind
}

}  // namespace
}  // namespace tandem::cable::test
