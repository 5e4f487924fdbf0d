// Determinism (same inputs -> same bits), the state digest, and the force filter.
#include <gtest/gtest.h>

#include <cstring>

#include "closed_loop.hpp"
#include "test_util.hpp"

namespace tandem::test {
namespace {

bool same_bits(const Vector8& a, const Vector8& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 8) == 0; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_telemetry(const ControllerTelemetry& a, const ControllerTelemetry& b) {
  bool eq = a.sample == b.sample && a.flags == b.flags && a.active_obstacles == b.active_obstacles &&
            a.task_rank == b.task_rank;
  for (double ControllerTelemetry::*m :
       {&ControllerTelemetry::potential_V, &ControllerTelemetry::potential_max_Vi, &ControllerTelemetry::A_V,
        &ControllerTelemetry::distance_band_error_m, &ControllerTelemetry::d_tilde_m_s,
        &ControllerTelemetry::gamma1_rate_cmd_rad_s, &ControllerTelemetry::altitude_error_m,
        &ControllerTelemetry::gamma2_error_rad, &ControllerTelemetry::gamma2_ref_rad, &ControllerTelemetry::d_m,
        &ControllerTelemetry::gamma1_rad, &ControllerTelemetry::gamma2_rad, &ControllerTelemetry::alpha_rad,
        &ControllerTelemetry::alpha_rate_rad_s, &ControllerTelemetry::h_m})
    eq = eq && same_bits(a.*m, b.*m);
  for (int i = 0; i < 2; ++i)
    eq = eq && same_bits(a.xy_error_m[i], b.xy_error_m[i]) && same_bits(a.psi_error_rad[i], b.psi_error_rad[i]) &&
         same_bits(a.f_filtered_n[i], b.f_filtered_n[i]) && same_bits(a.psi_ref_rad[i], b.psi_ref_rad[i]);
  for (int i = 0; i < 6; ++i) eq = eq && same_bits(a.conflict_norm[i], b.conflict_norm[i]);
  for (int i = 0; i < 4; ++i) eq = eq && same_bits(a.v_task[i], b.v_task[i]);
  return eq;
}

struct Record {
  std::vector<Vector8> v_c;
  std::vector<ControllerTelemetry> tm;
  std::vector<std::vector<double>> state;
};

Record run(Combination mode, double duration_s) {
  LoopConfig cfg;
  cfg.params.combination = mode;
  cfg.duration_s = duration_s;
  FigureEightReference ref;
  cfg.reference = [&](double t) { return ref.sample(t); };
  cfg.obstacles = [](double t, std::vector<ObstacleInput>* o) { section6_obstacles(t, o); };
  Record r;
  run_closed_loop(cfg, [&](const LoopSample& s) {
    r.v_c.push_back(s.out.v_c);
    r.tm.push_back(s.out.telemetry);
    if (s.j % 97 == 0) r.state.push_back(s.controller->state_vector());
  });
  return r;
}

TEST(Determinism, TwoRunsAreBitIdentical) {
  // 75 s of the Section 6 run: the spreading, the static obstacle, both force windows.
  for (auto mode : {Combination::kNested, Combination::kStrictAugmented}) {
    const Record a = run(mode, 75.0), b = run(mode, 75.0);
    ASSERT_EQ(a.v_c.size(), b.v_c.size());
    for (std::size_t i = 0; i < a.v_c.size(); ++i) {
      ASSERT_TRUE(same_bits(a.v_c[i], b.v_c[i])) << "sample " << i;
      ASSERT_TRUE(same_telemetry(a.tm[i], b.tm[i])) << "sample " << i;
    }
    ASSERT_EQ(a.state, b.state);
  }
}

TEST(Determinism, ResetReproducesAFreshController) {
  std::mt19937_64 rng(61);
  FormationController a(ControllerParams::section6());
  std::vector<ControllerInput> inputs;
  for (int k = 0; k < 200; ++k) {
    ControllerInput in = eq4_input(random_q(rng), random_rate(rng), 0.1, 0.0);
    in.f1_n = 5.0 + 0.01 * k;
    in.f2_n = 9.0 - 0.02 * k;
    inputs.push_back(in);
  }
  std::vector<Vector8> first;
  for (const auto& in : inputs) first.push_back(a.tick(in).v_c);
  const auto digest_first = a.state_vector();
  a.reset();
  EXPECT_EQ(a.samples(), 0u);
  for (std::size_t k = 0; k < inputs.size(); ++k) ASSERT_TRUE(same_bits(a.tick(inputs[k]).v_c, first[k])) << k;
  EXPECT_EQ(a.state_vector(), digest_first);
}

TEST(Determinism, ForceWindowIsTheMeanOfTheLastSixtySamples) {
  const ControllerParams p = ControllerParams::section6();
  FormationController ctrl(p);
  std::mt19937_64 rng(62);
  std::uniform_real_distribution<double> f(0.0, 20.0);
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  std::vector<double> f1s, f2s;
  for (int k = 0; k < 250; ++k) {
    in.f1_n = f(rng);
    in.f2_n = f(rng);
    f1s.push_back(in.f1_n);
    f2s.push_back(in.f2_n);
    const ControllerOutput out = ctrl.tick(in);
    const std::size_t n = std::min<std::size_t>(f1s.size(), 60);
    double s1 = 0.0, s2 = 0.0;
    for (std::size_t i = f1s.size() - n; i < f1s.size(); ++i) {
      s1 += f1s[i];
      s2 += f2s[i];
    }
    EXPECT_EQ(out.telemetry.f_filtered_n[0], s1 / n) << k;  // same order of summation: same bits
    EXPECT_EQ(out.telemetry.f_filtered_n[1], s2 / n) << k;
    EXPECT_EQ(bool(out.telemetry.flags & kFlagForceWindowFilling), k < 59) << k;
    // The digest carries the window, oldest first.
    const auto st = ctrl.state_vector();
    ASSERT_EQ(st.size(), 2u + 2u * 60u + 14u);
    EXPECT_EQ(st[0], static_cast<double>(k + 1));
    EXPECT_EQ(st[1], static_cast<double>(n));
    EXPECT_EQ(st[2 + n - 1], f1s.back());
    EXPECT_EQ(st[2 + 60 + n - 1], f2s.back());
    EXPECT_EQ(st[2], f1s[f1s.size() - n]);
  }
}

TEST(Determinism, RhoMayChangeAtAnySample) {
  // gamma1 command switches sign on the very sample rho changes (equal forces, 1/2 -> 2/3).
  FormationController ctrl(ControllerParams::section6());
  Vector8 q;
  q << 2.0, 0.0, 8.0, 0.0, -2.0, 0.0, 8.0, 0.0;
  ControllerInput in = eq4_input(q, Vector8::Zero(), 0.0, 0.0);
  in.f1_n = in.f2_n = 10.0;
  EXPECT_EQ(ctrl.tick(in).telemetry.gamma1_rate_cmd_rad_s, 0.0);
  in.reference.rho = 2.0 / 3.0;
  EXPECT_LT(ctrl.tick(in).telemetry.gamma1_rate_cmd_rad_s, 0.0);
  in.reference.rho = 0.25;
  EXPECT_GT(ctrl.tick(in).telemetry.gamma1_rate_cmd_rad_s, 0.0);
}

}  // namespace
}  // namespace tandem::test
