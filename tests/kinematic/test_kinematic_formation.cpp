// Ideal vehicles and the payload models of tandem_kinematic_core.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tandem/kinematic/kinematic_formation.hpp"

namespace tandem::kinematic {
namespace {

Vector8 config(const Vector3& xi1, const Vector3& xi2, double psi1 = 0.0, double psi2 = 0.0) {
  Vector8 q;
  q << xi1, psi1, xi2, psi2;
  return q;
}

Vector8 random_config(std::mt19937_64& rng, double d_max = 7.9) {
  std::uniform_real_distribution<double> box(-5.0, 5.0), d(0.5, d_max), g1(-1.4, 1.4), ang(-3.1, 3.1);
  const Vector3 xi1(box(rng), box(rng), 20.0 + box(rng));
  const double a1 = g1(rng), a2 = ang(rng);
  return config(xi1, xi1 + d(rng) * Vector3(std::cos(a1) * std::cos(a2), std::cos(a1) * std::sin(a2), std::sin(a1)),
                ang(rng), ang(rng));
}

TEST(KinematicVehicles, HeldCommandIntegratesExactly) {
  KinematicFormation f(KinematicParams{}, config({1, 2, 3}, {4, 5, 6}, 3.0, -3.0), PayloadModelKind::kHanging);
  Vector8 v;
  v << 0.1, -0.2, 0.3, 0.5, -0.4, 0.0, 0.25, -0.5;
  for (int k = 0; k < 60; ++k) f.step(v, 1.0 / 60.0);
  EXPECT_NEAR(f.q()(0), 1.1, 1e-12);
  EXPECT_NEAR(f.q()(6), 6.25, 1e-12);
  EXPECT_EQ(f.q_dot(), v);
  // Headings wrap to (-pi, pi]: 3 + 0.5 -> 3.5 - 2 pi.
  EXPECT_NEAR(f.q()(3), 3.5 - 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(f.q()(7), -3.5 + 2 * std::numbers::pi, 1e-12);
}

TEST(KinematicVehicles, ControllerSampleSchedule) {
  // k_j = floor(j * 1000 / 60): 0, 16, 33, 50, ... , 1000 at j = 60.
  EXPECT_EQ(controller_sample_step(0, 60), 0);
  EXPECT_EQ(controller_sample_step(1, 60), 16);
  EXPECT_EQ(controller_sample_step(2, 60), 33);
  EXPECT_EQ(controller_sample_step(3, 60), 50);
  EXPECT_EQ(controller_sample_step(60, 60), 1000);
  EXPECT_EQ(controller_sample_step(14400, 60), 240000);
  EXPECT_EQ(controller_sample_step(7, 500), 14);
}

TEST(HangingPayload, LevelVehiclesGiveEq4WithZeroSwing) {
  const KinematicParams p;
  for (double d : {1.0, 3.0, 5.0, 7.5}) {
    const Vector8 q = config({d / 2, 0, 10}, {-d / 2, 0, 10});
    const PayloadState s = hanging_payload(q, Vector8::Zero(), p);
    const double h = std::sqrt(16.0 - d * d / 4);
    EXPECT_NEAR((s.p_world_m - Vector3(0, 0, 10 - h)).norm(), 0.0, 1e-12) << d;
    EXPECT_TRUE(s.cable1_taut && s.cable2_taut);
    // Statics: each cable carries W/2 / cos(theta), cos(theta) = h / l.
    EXPECT_NEAR(s.f1_n, p.weight_n() / 2 * 4.0 / h, 1e-9) << d;
    EXPECT_NEAR(s.f2_n, s.f1_n, 1e-9);
    EXPECT_NEAR((s.f1_world_n + s.f2_world_n - Vector3(0, 0, -p.weight_n())).norm(), 0.0, 1e-9);
  }
}

TEST(HangingPayload, StaticsAndCableLengthsAtRandomConfigurations) {
  const KinematicParams p;
  std::mt19937_64 rng(71);
  int both = 0, single = 0;
  for (int c = 0; c < 500; ++c) {
    const Vector8 q = random_config(rng);
    const PayloadState s = hanging_payload(q, Vector8::Zero(), p);
    ASSERT_FALSE(s.on_ground);
    const Vector3 xi1 = q.segment<3>(0), xi2 = q.segment<3>(4);
    const double l1 = (s.p_world_m - xi1).norm(), l2 = (s.p_world_m - xi2).norm();
    EXPECT_LE(l1, 4.0 + 1e-9);
    EXPECT_LE(l2, 4.0 + 1e-9);
    if (s.cable1_taut) EXPECT_NEAR(l1, 4.0, 1e-9);
    if (s.cable2_taut) EXPECT_NEAR(l2, 4.0, 1e-9);
    // The load on the vehicles balances the weight exactly (quasi-static).
    EXPECT_NEAR((s.f1_world_n + s.f2_world_n - Vector3(0, 0, -p.weight_n())).norm(), 0.0, 1e-8) << c;
    // It is the lowest point that both cables allow: lowering it along -z breaks a cable.
    const Vector3 lower = s.p_world_m - Vector3(0, 0, 1e-6);
    EXPECT_TRUE((lower - xi1).norm() > 4.0 || (lower - xi2).norm() > 4.0) << c;
    (s.cable1_taut && s.cable2_taut) ? ++both : ++single;
  }
  EXPECT_GT(both, 100);
  EXPECT_GT(single, 20);
}

TEST(HangingPayload, HigherVehicleCarriesMore) {
  const KinematicParams p;
  double prev_ratio = 1.0;
  for (double dz : {0.2, 0.5, 1.0, 1.5}) {
    const Vector8 q = config({2, 0, 10 + dz / 2}, {-2, 0, 10 - dz / 2});
    const PayloadState s = hanging_payload(q, Vector8::Zero(), p);
    const double ratio = s.f1_n / s.f2_n;
    EXPECT_GT(ratio, prev_ratio) << dz;
    prev_ratio = ratio;
  }
  // Far enough above, vehicle 1 holds it alone, straight down.
  const Vector8 q = config({0.5, 0, 14}, {-0.5, 0, 10});
  const PayloadState s = hanging_payload(q, Vector8::Zero(), p);
  EXPECT_TRUE(s.cable1_taut);
  EXPECT_FALSE(s.cable2_taut);
  EXPECT_EQ(s.f2_n, 0.0);
  EXPECT_NEAR((s.p_world_m - Vector3(0.5, 0, 10)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.f1_n, p.weight_n(), 1e-9);
}

TEST(HangingPayload, ContinuousAcrossTheSlackBoundary) {
  // Raise vehicle 1 through the point where cable 2 goes slack: position and forces continuous.
  const KinematicParams p;
  Vector3 prev_p = Vector3::Zero();
  double prev_f2 = -1;
  bool seen_both = false, seen_single = false;
  for (int k = 0; k <= 4000; ++k) {
    const double z1 = 10.0 + 4.0 * k / 4000.0;
    const PayloadState s = hanging_payload(config({1.5, 0, z1}, {-1.5, 0, 10}), Vector8::Zero(), p);
    if (k > 0) {
      EXPECT_LT((s.p_world_m - prev_p).norm(), 5e-3) << z1;
      EXPECT_LT(std::abs(s.f2_n - prev_f2), 0.2) << z1;
    }
    seen_both |= s.cable2_taut;
    seen_single |= !s.cable2_taut;
    prev_p = s.p_world_m;
    prev_f2 = s.f2_n;
  }
  EXPECT_TRUE(seen_both && seen_single);
}

template <class F>
Vector3 fd_velocity(F position_of, const Vector8& q, const Vector8& q_dot) {
  const double eps = 1e-6;
  return (position_of(q + eps * q_dot) - position_of(q - eps * q_dot)) / (2 * eps);
}

TEST(HangingPayload, VelocityIsTheDerivativeOfThePosition) {
  const KinematicParams p;
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int c = 0; c < 500; ++c) {
    const Vector8 q = random_config(rng);
    Vector8 q_dot;
    for (int i = 0; i < 8; ++i) q_dot(i) = u(rng);
    const PayloadState s = hanging_payload(q, q_dot, p);
    const Vector3 fd = fd_velocity([&](const Vector8& x) { return hanging_payload(x, q_dot, p).p_world_m; }, q, q_dot);
    const PayloadState sp = hanging_payload(q + 1e-6 * q_dot, q_dot, p), sm = hanging_payload(q - 1e-6 * q_dot, q_dot, p);
    if (sp.cable2_taut != sm.cable2_taut || sp.cable1_taut != sm.cable1_taut) continue;  // on the boundary
    EXPECT_LT((s.v_world_m_s - fd).norm(), 1e-6 * (1 + fd.norm())) << c;
  }
}

TEST(SwingPayload, IsEq4WithItsExactVelocity) {
  const KinematicParams p;
  std::mt19937_64 rng(73);
  std::uniform_real_distribution<double> u(-1, 1), a(-1.2, 1.2);
  for (int c = 0; c < 500; ++c) {
    const Vector8 q = random_config(rng);
    Vector8 q_dot;
    for (int i = 0; i < 8; ++i) q_dot(i) = u(rng);
    const SwingState sw{a(rng), u(rng)};
    const PayloadState s = swing_payload(q, q_dot, sw, p);
    const Vector3 xi1 = q.segment<3>(0), xi2 = q.segment<3>(4);
    const double d = (xi2 - xi1).norm(), h = std::sqrt(16 - d * d / 4);
    const double g2 = std::atan2(xi2.y() - xi1.y(), xi2.x() - xi1.x());
    const Vector3 eq4 = 0.5 * (xi1 + xi2) +
                        h * Vector3(std::sin(sw.alpha_rad) * std::sin(g2), -std::sin(sw.alpha_rad) * std::cos(g2),
                                    -std::cos(sw.alpha_rad));
    EXPECT_LT((s.p_world_m - eq4).norm(), 1e-12);
    const double eps = 1e-6;
    auto pos = [&](double t) {
      return swing_payload(q + t * q_dot, q_dot, SwingState{sw.alpha_rad + t * sw.alpha_rate_rad_s, 0}, p).p_world_m;
    };
    const Vector3 fd = (pos(eps) - pos(-eps)) / (2 * eps);
    EXPECT_LT((s.v_world_m_s - fd).norm(), 1e-6 * (1 + fd.norm())) << c;
  }
}

TEST(Payload, GroundContactAndOverstretch) {
  const KinematicParams p;
  // Section 6 start: vehicles 0.25 m up, payload on the ground below the midpoint, no load.
  const PayloadState s = hanging_payload(config({7, 2, 0.25}, {5, 2, 0.25}), Vector8::Zero(), p);
  EXPECT_TRUE(s.on_ground);
  EXPECT_NEAR((s.p_world_m - Vector3(6, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.f1_n, 0.0);
  EXPECT_EQ(s.f2_n, 0.0);
  EXPECT_FALSE(s.cable1_taut || s.cable2_taut);
  // d > 2l: flagged, finite.
  const PayloadState o = hanging_payload(config({5, 0, 10}, {-5, 0, 10}), Vector8::Zero(), p);
  EXPECT_TRUE(o.overstretched);
  EXPECT_TRUE(o.p_world_m.allFinite());
  const PayloadState o2 = swing_payload(config({5, 0, 10}, {-5, 0, 10}), Vector8::Zero(), SwingState{0.3, 0.1}, p);
  EXPECT_TRUE(o2.overstretched);
  EXPECT_TRUE(o2.p_world_m.allFinite() && o2.v_world_m_s.allFinite());
  // Vertically stacked: the upper vehicle holds the load alone.
  const PayloadState v = hanging_payload(config({0, 0, 14}, {0, 0, 11}), Vector8::Zero(), p);
  EXPECT_TRUE(v.cable1_taut && !v.cable2_taut);
  EXPECT_NEAR(v.p_world_m.z(), 10.0, 1e-12);
}

TEST(PendulumPayload, SmallSwingPeriodAndExcitationSign) {
  KinematicParams p;
  p.pendulum_damping_1_s = 0.0;
  const Vector8 q = config({2, 0, 10}, {-2, 0, 10});  // gamma2 = pi: swing direction e = [0, 1, 0]
  KinematicFormation f(p, q, PayloadModelKind::kPendulum);
  // A sudden velocity of both vehicles along +y (the swing direction): the payload lags, alpha
  // starts decreasing.
  Vector8 v = Vector8::Zero();
  v(1) = v(5) = 0.01;
  f.step(v, 1e-3);
  EXPECT_LT(f.swing().alpha_rate_rad_s, 0.0);
  // Then free: period 2 pi sqrt(h / g) for small swings, energy conserved without damping.
  const double h = std::sqrt(12.0);
  double last_cross = -1, period = 0;
  double prev = f.swing().alpha_rad;
  for (int k = 1; k < 40000; ++k) {
    f.step(v, 1e-3);
    const double a = f.swing().alpha_rad;
    if (prev < 0 && a >= 0) {
      if (last_cross > 0) period = k * 1e-3 - last_cross;
      last_cross = k * 1e-3;
    }
    prev = a;
  }
  EXPECT_NEAR(period, 2 * std::numbers::pi * std::sqrt(h / p.gravity_m_s2), 2e-3);
  const PayloadState s = f.payload();
  EXPECT_TRUE(s.p_world_m.allFinite());
}

}  // namespace
}  // namespace tandem::kinematic
