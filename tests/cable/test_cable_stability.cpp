// Stability: 60 s of free motion after a 0.5 m disturbance, without drag (air friction and
// drag off): the mechanical energy never rises by more than 1 %, and no NaN.
//
// Disturbance: the payload held 0.5 m away from its equilibrium ([0.3, 0.4, 0] m), the cables
// in static equilibrium around it (a constrained solve of the core), then released at rest.
// "1 %" is taken against the disturbance energy E(0) - E_eq (the energy above the hanging
// equilibrium), which is far stricter than against the total: the check is that E(t) never
// exceeds any earlier E(s) by more than 1 % of it. Run with the springs' own friction
// (Table 1) and, because that friction could hide an integrator gain, without it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

void run_stability(double spring_friction_n_s_m) {
  CableParams prm = table1_no_air();
  prm.spring_friction_n_s_m = spring_friction_n_s_m;
  CableModel model(prm);
  const Eigen::Vector3d j0(2.0, 0.0, 6.0), j1(-2.0, 0.0, 6.0);
  const JointStates js = fixed_joints(j0, j1);
  const CableState eq = hanging_equilibrium(model, {j0, j1});
  const double e_eq = model.mechanical_energy_j(eq, js);

  EquilibriumOptions held;
  held.pinned_payload_world_m = eq.p_world_m(eq.payload_index()) + Eigen::Vector3d(0.3, 0.4, 0.0);
  CableState s = hanging_equilibrium(model, {j0, j1}, held);
  const double e0 = model.mechanical_energy_j(s, js);
  const double disturbance_j = e0 - e_eq;
  ASSERT_GT(disturbance_j, 0.0);

  const WindField calm;
  double e_min_so_far = e0, worst_rise_j = 0.0, e_max = e0;
  bool finite = true;
  const int steps = 60000;
  for (int k = 0; k < steps && finite; ++k) {
    model.step(s, js, calm, k * kDtNs, kDtNs);
    finite = s.flat.allFinite();
    const double e = model.mechanical_energy_j(s, js);
    worst_rise_j = std::max(worst_rise_j, e - e_min_so_far);
    e_min_so_far = std::min(e_min_so_far, e);
    e_max = std::max(e_max, e);
  }
  const double e_end = model.mechanical_energy_j(s, js);
  std::printf("[stability c=%.2f] E_eq %.6f J, disturbance %.6f J; after 60 s E - E_eq = %.6f J (%.2f %% of the "
              "disturbance left); worst rise over an earlier value %.3g J = %.4f %% of the disturbance "
              "(%.3g %% of E); max E - E(0) = %.3g J\n",
              spring_friction_n_s_m, e_eq, disturbance_j, e_end - e_eq, 100.0 * (e_end - e_eq) / disturbance_j,
              worst_rise_j, 100.0 * worst_rise_j / disturbance_j, 100.0 * worst_rise_j / e0, e_max - e0);
  EXPECT_TRUE(finite);
  EXPECT_LE(worst_rise_j, 0.01 * disturbance_j);
  EXPECT_LE(e_max - e0, 0.01 * disturbance_j);
}

TEST(CableStability, SixtySecondsAfterHalfMetreDisturbanceWithSpringFriction) { run_stability(table1().spring_friction_n_s_m); }

TEST(CableStability, SixtySecondsAfterHalfMetreDisturbanceUndamped) { run_stability(0.0); }

}  // namespace
}  // namespace tandem::cable::test
