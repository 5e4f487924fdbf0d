// The Section 6 figure-eight and the task-4 orientation references.
#include <gtest/gtest.h>

#include "tandem/controller/reference_trajectory.hpp"
#include "test_util.hpp"

namespace tandem::test {
namespace {

TEST(Reference, FigureEightDerivativesAreConsistent) {
  const FigureEightReference ref;
  const double eps = 1e-4;
  for (int i = 0; i <= 480; ++i) {
    const double t = 0.5 * i;
    const ReferenceSample s = ref.sample(t), sp = ref.sample(t + eps), sm = ref.sample(t - eps);
    EXPECT_LT((s.v_m_s - (sp.p_m - sm.p_m) / (2 * eps)).norm(), 1e-8) << t;
    EXPECT_LT((s.a_m_s2 - (sp.v_m_s - sm.v_m_s) / (2 * eps)).norm(), 1e-8) << t;
    EXPECT_LT((s.j_m_s3 - (sp.a_m_s2 - sm.a_m_s2) / (2 * eps)).norm(), 1e-8) << t;
  }
  // Section 6: [r cos(2 pi t/T), r sin(4 pi t/T), 2 + 10 t/T], r = 6, T = 240.
  const ReferenceSample s0 = ref.sample(0.0), s60 = ref.sample(60.0), s240 = ref.sample(240.0);
  EXPECT_NEAR((s0.p_m - Vector3(6.0, 0.0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s60.p_m - Vector3(0.0, 0.0, 4.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s240.p_m - Vector3(6.0, 0.0, 12.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(ref.sample_ns(60'000'000'000).p_m, s60.p_m);
}

TEST(Reference, RhoScheduleSwitchesAt190s) {
  const FigureEightReference ref;
  EXPECT_EQ(ref.sample(189.999).rho, 0.5);
  EXPECT_EQ(ref.sample(190.0).rho, 2.0 / 3.0);
  EXPECT_EQ(ref.sample(240.0).rho, 2.0 / 3.0);
}

// Independent construction: the desired vehicle x-y paths x* +- D/2 v_hat (Section 4.1), their
// velocities by central difference, their headings by atan2.
Vector2 desired_vehicle_xy(const FigureEightReference& ref, double t, int vehicle, double D) {
  const ReferenceSample s = ref.sample(t);
  const Vector2 v = s.v_m_s.head<2>();
  const double sign = vehicle == 1 ? 1.0 : -1.0;
  return s.p_m.head<2>() + sign * D / 2.0 * v / v.norm();
}

TEST(Reference, HeadingsAndRatesMatchTheDesiredVehiclePaths) {
  const FigureEightReference ref;
  const double D = 4.0;  // (d_m + d_M)/2
  const double eps = 1e-4;
  for (int i = 0; i <= 960; ++i) {
    const double t = 0.25 * i;
    const ReferenceSample s = ref.sample(t);
    const HeadingReference hr = heading_reference(s.v_m_s, s.a_m_s2, s.j_m_s3, D / 2.0, 1e-6);
    ASSERT_TRUE(hr.formation_defined);
    // gamma2* points from vehicle 1 to vehicle 2: against the reference velocity (erratum 4).
    const Vector2 back(std::cos(hr.gamma2_rad), std::sin(hr.gamma2_rad));
    EXPECT_NEAR(back.dot(s.v_m_s.head<2>().normalized()), -1.0, 1e-12) << t;
    auto g2_at = [&](double tt) {
      const ReferenceSample r = ref.sample(tt);
      return std::atan2(r.v_m_s.y(), r.v_m_s.x());
    };
    EXPECT_NEAR(hr.gamma2_rate_rad_s, wrap_angle(g2_at(t + eps) - g2_at(t - eps)) / (2 * eps), 1e-7) << t;
    for (int v = 1; v <= 2; ++v) {
      ASSERT_TRUE(hr.vehicle_defined[v - 1]);
      auto psi_at = [&](double tt) {
        const Vector2 pd = (desired_vehicle_xy(ref, tt + 1e-5, v, D) - desired_vehicle_xy(ref, tt - 1e-5, v, D)) / 2e-5;
        return std::atan2(pd.y(), pd.x());
      };
      EXPECT_NEAR(wrap_angle(hr.psi_rad[v - 1] - psi_at(t)), 0.0, 1e-7) << "vehicle " << v << " t " << t;
      const double fd_rate = wrap_angle(psi_at(t + eps) - psi_at(t - eps)) / (2 * eps);
      EXPECT_NEAR(hr.psi_rate_rad_s[v - 1], fd_rate, 2e-5) << "vehicle " << v << " t " << t;
    }
  }
}

TEST(Reference, HeadingUndefinedAtRest) {
  const HeadingReference hr = heading_reference(Vector3(0, 0, 0.3), Vector3(0.1, 0, 0), Vector3::Zero(), 2.0, 1e-6);
  EXPECT_FALSE(hr.formation_defined);
  EXPECT_FALSE(hr.vehicle_defined[0]);
  EXPECT_FALSE(hr.vehicle_defined[1]);
  EXPECT_EQ(hr.gamma2_rate_rad_s, 0.0);
}

TEST(Reference, VehicleHeadingsDefinedOnTightTurns) {
  // The offset D/2 v_hat moves normal to v_hat only, so |p_i*_dot| >= |v*_xy| even on a circle
  // of radius D/2, and the headings stay defined wherever gamma2* is.
  for (double R : {0.5, 2.0, 10.0}) {
    const double w = 0.3, t = 1.0;
    const Vector3 v(-R * w * std::sin(w * t), R * w * std::cos(w * t), 0.0);
    const Vector3 a(-R * w * w * std::cos(w * t), -R * w * w * std::sin(w * t), 0.0);
    const Vector3 j(R * w * w * w * std::sin(w * t), -R * w * w * w * std::cos(w * t), 0.0);
    const HeadingReference hr = heading_reference(v, a, j, 2.0, 1e-6);
    EXPECT_TRUE(hr.formation_defined && hr.vehicle_defined[0] && hr.vehicle_defined[1]) << R;
    // On a circle the vehicle paths are circles too: same turn rate as the reference.
    EXPECT_NEAR(hr.psi_rate_rad_s[0], w, 1e-12) << R;
    EXPECT_NEAR(hr.psi_rate_rad_s[1], w, 1e-12) << R;
  }
}

}  // namespace
}  // namespace tandem::test
