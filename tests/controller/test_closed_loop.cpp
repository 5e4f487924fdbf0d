#include <gtest/gtest.h>
#include <cstdio>
#include "closed_loop.hpp"

using namespace tandem::test;
using tandem::controller::FigureEightReference;

static ReferenceSample straight(double t, double vx, double z) { ReferenceSample r; r.p_m = Vector3(vx * t, 0, z); r.v_m_s = Vector3(vx, 0, 0); return r; }

TEST(Explore, Band) {
  for (double d0 : {2.0, 6.5}) {
    LoopConfig cfg; cfg.duration_s = 60;
    cfg.q0 << d0/2, 0, 9, 0, -d0/2, 0, 9, 0;
    cfg.reference = [](double t){ return straight(t, 0.5, 6); };
    double t_in = -1; int nonzero_after = 0; double last_d = 0;
    run_closed_loop(cfg, [&](const LoopSample& s) {
      const auto& tm = s.out.telemetry;
      if (t_in < 0 && tm.d_m >= 3 && tm.d_m <= 5) t_in = s.t_s;
      if (t_in >= 0 && tm.d_tilde_m_s != 0) nonzero_after++;
      if (s.j % 300 == 0) std::printf("d0=%.1f t=%.1f d=%.9f dtilde=%.3g ez=%.4f ex=%.4f\n", d0, s.t_s, tm.d_m, tm.d_tilde_m_s, tm.altitude_error_m, tm.xy_error_m[0]);
      last_d = tm.d_m;
    });
    std::printf("d0=%.1f enters band at %.3f, nonzero after %d, final d %.12f\n", d0, t_in, nonzero_after, last_d);
  }
}

TEST(Explore, Episodes) {
 for (int which = 0; which < 3; ++which) {
  LoopConfig cfg;
  FigureEightReference ref;
  cfg.reference = [&](double t) { return ref.sample(t); };
  cfg.obstacles = [which](double t, std::vector<ObstacleInput>* o) { section6_obstacles(t, o); if (which == 1) o->resize(1); if (which == 2) o->erase(o->begin()); };
  double v_entry = 0, worst_ratio = 0; bool prev_active = false; double last_active_t = -100;
  double worst_after_recover = 0; double worst_g2 = 0, worst_d_dev = 0;
  run_closed_loop(cfg, [&](const LoopSample& s) {
    const auto& tm = s.out.telemetry;
    bool act = tm.active_obstacles > 0;
    if (act && !prev_active) v_entry = tm.potential_V;
    if (act) { worst_ratio = std::max(worst_ratio, tm.potential_V / v_entry); last_active_t = s.t_s; }
    prev_active = act;
    if (s.t_s > 25 && s.t_s - last_active_t > 25) { worst_after_recover = std::max({worst_after_recover, std::abs(tm.xy_error_m[0]), std::abs(tm.xy_error_m[1]), std::abs(tm.altitude_error_m)}); worst_g2 = std::max(worst_g2, std::abs(tm.gamma2_error_rad)); worst_d_dev = std::max(worst_d_dev, std::abs(tm.distance_band_error_m)); }
  });
  std::printf("which %d V/V_entry worst %.6f; after 25 s clear: err %.5f, g2 %.5f, d out of band %.5f\n", which, worst_ratio, worst_after_recover, worst_g2, worst_d_dev);
 }
}

TEST(Explore, Swing) {
  for (int variant = 0; variant < 6; ++variant) {
    auto model = variant == 0 ? PayloadModelKind::kGivenSwing : PayloadModelKind::kPendulum;
    LoopConfig cfg; cfg.model = model; cfg.kin.ground_contact = false;
    cfg.params.swing_feedforward = variant <= 1;
    cfg.kin.pendulum_damping_1_s = variant <= 2 ? 0.2 : (variant == 3 ? 0.35 : (variant == 4 ? 0.5 : 1.0));
    FigureEightReference ref;
    cfg.reference = [&](double t) { return ref.sample(t); };
    cfg.swing = [](double t) { return tandem::kinematic::SwingState{0.2 * std::sin(1.3 * t), 0.26 * std::cos(1.3 * t)}; };
    cfg.q0 << 7, 0, 2 + std::sqrt(16.0 - 4.0), 0, 5, 0, 2 + std::sqrt(16.0 - 4.0), 0;
    cfg.q0(0) = 6; cfg.q0(1) = 2; cfg.q0(4) = 6; cfg.q0(5) = -2;  // along y already? vehicle1 ahead at +y
    double worst = 0, amax = 0;
    run_closed_loop(cfg, [&](const LoopSample& s) {
      const auto& tm = s.out.telemetry;
      if (s.t_s > 20) worst = std::max({worst, std::abs(tm.xy_error_m[0]), std::abs(tm.xy_error_m[1]), std::abs(tm.altitude_error_m)});
      amax = std::max(amax, std::abs(tm.alpha_rad));
    });
    std::printf("variant %d model %d: worst err after 20 s %.6f, alpha max %.4f\n", variant, (int)model, worst, amax);
  }
}
