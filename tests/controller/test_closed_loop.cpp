// The controller in closed loop with ideal vehicles (q_dot = v_c held between 60 Hz samples)
// and the kinematic payload models (tandem_kinematic_core). Figures measured here are printed
// (and recorded as test properties) for the report.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"

namespace tandem::test {
namespace {

using controller::FigureEightReference;
using controller::RhoSchedule;
using controller::TaskSet;

ReferenceSample straight(double t, const Vector3& p0, const Vector3& v) {
  ReferenceSample r;
  r.p_m = p0 + t * v;
  r.v_m_s = v;
  r.rho = 0.5;
  return r;
}

Vector3 centre_of(const LoopSample& s) { return (s.q.segment<3>(0) + s.q.segment<3>(4) + s.payload.p_world_m) / 3.0; }

TEST(ClosedLoop, FigureEightTrackedWithinOneCentimetre) {
  // Section 6 start (payload on the ground under slack cables), no obstacles, rho = 1/2.
  LoopConfig cfg;
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  cfg.reference = [&](double t) { return ref.sample(t); };
  double liftoff = -1.0, z_at_20 = 0.0, z_last_above_1cm = 0.0, worst_xy_after20 = 0.0, worst_z_late = 0.0;
  double worst_g2 = 0.0, worst_psi = 0.0;
  run_closed_loop(cfg, [&](const LoopSample& s) {
    const auto& tm = s.out.telemetry;
    if (liftoff < 0 && !s.payload.on_ground) liftoff = s.t_s;
    if (std::abs(s.t_s - 20.0) < 1e-9) z_at_20 = tm.altitude_error_m;
    if (std::abs(tm.altitude_error_m) >= 0.01) z_last_above_1cm = s.t_s;
    if (s.t_s >= 20.0) {
      worst_xy_after20 = std::max({worst_xy_after20, std::abs(tm.xy_error_m[0]), std::abs(tm.xy_error_m[1])});
      worst_g2 = std::max(worst_g2, std::abs(tm.gamma2_error_rad));
      worst_psi = std::max({worst_psi, std::abs(tm.psi_error_rad[0]), std::abs(tm.psi_error_rad[1])});
    }
    if (liftoff >= 0 && s.t_s >= liftoff + 20.0) worst_z_late = std::max(worst_z_late, std::abs(tm.altitude_error_m));
  });
  note("liftoff_s", liftoff);
  note("z_error_at_20s_m", z_at_20);
  note("z_error_below_1cm_from_s", z_last_above_1cm);
  note("max_xy_error_after_20s_m", worst_xy_after20);
  note("max_z_error_20s_after_liftoff_m", worst_z_late);
  note("max_gamma2_error_after_20s_rad", worst_g2);
  note("max_psi_error_after_20s_rad", worst_psi);
  EXPECT_GT(liftoff, 0.0);
  EXPECT_LT(worst_xy_after20, 0.01);
  // The altitude error cannot shrink while the payload sits on the ground; 20 s after lift-off
  // it is below 1 cm. (At t = 20 s it is ~1.7 cm: the tanh law with k = 0.75, 0.475 needs
  // ~14 s from the ~2.3 m error at lift-off.)
  EXPECT_LT(worst_z_late, 0.01);
  EXPECT_LT(worst_g2, 0.01);
  EXPECT_LT(worst_psi, 0.01);
}

TEST(ClosedLoop, AirborneStartConvergesWithinTwentySeconds) {
  // Payload already hanging (cables taut), 2 m off in y and ~1.8 m low: < 1 cm after 20 s.
  LoopConfig cfg;
  cfg.q0(2) = cfg.q0(6) = 4.1;
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  cfg.reference = [&](double t) { return ref.sample(t); };
  cfg.duration_s = 60.0;
  double worst = 0.0, initial = -1.0;
  run_closed_loop(cfg, [&](const LoopSample& s) {
    ASSERT_FALSE(s.payload.on_ground);
    if (initial < 0) initial = max_abs_xyz_error(s.out.telemetry);
    if (s.t_s >= 20.0) worst = std::max(worst, max_abs_xyz_error(s.out.telemetry));
  });
  note("airborne_initial_error_m", initial);
  note("airborne_max_xyz_error_after_20s_m", worst);
  EXPECT_GT(initial, 1.5);
  EXPECT_LT(worst, 0.01);
}

struct Episode {
  double start_s, end_s;
  double v_entry, v_max;
};

TEST(ClosedLoop, Section6FigureEightWithBothObstacles) {
  LoopConfig cfg;
  const FigureEightReference ref;  // rho 1/2, 2/3 from 190 s
  cfg.reference = [&](double t) { return ref.sample(t); };
  cfg.obstacles = [](double t, std::vector<ObstacleInput>* o) { section6_obstacles(t, o); };
  std::vector<Episode> episodes[2];
  bool was_active[2] = {false, false};
  double V_max_total = 0.0, min_body_dist[2] = {1e9, 1e9};
  double closest_centre[2] = {1e9, 1e9}, centre_z_at_closest[2] = {0, 0};
  double last_any_active = -1e9, first_band_entry = -1.0, first_activation = -1.0;
  int nonzero_band_cmd_before_obstacles = 0;
  double d_min_all = 1e9, d_max_all = 0.0, worst_band_clear = 0.0, worst_g2_clear = 0.0, worst_err_clear = 0.0;
  double worst_dz_before_190 = 0.0;
  double dz_240 = 0.0, f_ratio_240 = 0.0, worst_after_190_clear = 0.0, err_240 = 0.0;
  const double gap_s = 5.0;  // episodes closer than this are one encounter
  run_closed_loop(cfg, [&](const LoopSample& s) {
    const auto& tm = s.out.telemetry;
    const auto flags = s.controller->active_obstacle_flags();
    const Vector3 xc = centre_of(s);
    for (int i = 0; i < 2; ++i) {
      const Vector3 po = (*s.obstacles)[static_cast<std::size_t>(i)].p_world_m;
      const bool act = flags[static_cast<std::size_t>(i)] != 0;
      const double Vi = controller::raw_potential(xc, po, {});
      if (act && !was_active[i]) {
        if (episodes[i].empty() || s.t_s - episodes[i].back().end_s > gap_s)
          episodes[i].push_back({s.t_s, s.t_s, Vi, Vi});
      }
      if (act) {
        episodes[i].back().end_s = s.t_s;
        episodes[i].back().v_max = std::max(episodes[i].back().v_max, Vi);
      }
      was_active[i] = act;
      min_body_dist[i] = std::min({min_body_dist[i], (s.q.segment<3>(0) - po).norm(), (s.q.segment<3>(4) - po).norm(),
                                   (s.payload.p_world_m - po).norm()});
      if ((xc - po).norm() < closest_centre[i]) {
        closest_centre[i] = (xc - po).norm();
        centre_z_at_closest[i] = xc.z();
      }
    }
    V_max_total = std::max(V_max_total, tm.potential_V);
    if (tm.active_obstacles > 0) {
      last_any_active = s.t_s;
      if (first_activation < 0) first_activation = s.t_s;
    }
    if (first_band_entry < 0 && tm.distance_band_error_m == 0.0 && s.t_s > 1.0) first_band_entry = s.t_s;
    if (first_band_entry >= 0 && first_activation < 0 && tm.d_tilde_m_s != 0.0) ++nonzero_band_cmd_before_obstacles;
    if (s.t_s > 12.0) {
      d_min_all = std::min(d_min_all, tm.d_m);
      d_max_all = std::max(d_max_all, tm.d_m);
    }
    const bool clear = s.t_s > 25.0 && s.t_s - last_any_active > 25.0;
    if (clear) {
      worst_band_clear = std::max(worst_band_clear, std::abs(tm.distance_band_error_m));
      worst_g2_clear = std::max(worst_g2_clear, std::abs(tm.gamma2_error_rad));
      if (s.t_s < 190.0) worst_err_clear = std::max(worst_err_clear, max_abs_xyz_error(tm));
    }
    if (clear && s.t_s >= 190.0) worst_after_190_clear = std::max(worst_after_190_clear, max_abs_xyz_error(tm));
    err_240 = max_abs_xyz_error(tm);
    if (clear && s.t_s < 190.0) worst_dz_before_190 = std::max(worst_dz_before_190, std::abs(s.q(2) - s.q(6)));
    dz_240 = s.q(2) - s.q(6);
    f_ratio_240 = tm.f_filtered_n[0] / tm.f_filtered_n[1];
  });
  const char* names[2] = {"static", "moving"};
  for (int i = 0; i < 2; ++i) {
    for (std::size_t e = 0; e < episodes[i].size(); ++e) {
      const std::string k = std::string(names[i]) + "_episode" + std::to_string(e);
      note(k + "_detected_s", episodes[i][e].start_s);
      note(k + "_last_active_s", episodes[i][e].end_s);
      note(k + "_V_entry", episodes[i][e].v_entry);
      note(k + "_Vi_max", episodes[i][e].v_max);
    }
    note(std::string(names[i]) + "_min_distance_to_any_body_m", min_body_dist[i]);
    note(std::string(names[i]) + "_min_centre_distance_m", closest_centre[i]);
    note(std::string(names[i]) + "_centre_z_at_closest_m", centre_z_at_closest[i]);
  }
  note("V_max", V_max_total);
  note("d_min_after_12s_m", d_min_all);
  note("d_max_after_12s_m", d_max_all);
  note("first_band_entry_s", first_band_entry);
  note("band_error_max_25s_clear_m", worst_band_clear);
  note("gamma2_error_max_25s_clear_rad", worst_g2_clear);
  note("xyz_error_max_25s_clear_before_190s_m", worst_err_clear);
  note("xyz_error_max_25s_clear_after_190s_m", worst_after_190_clear);
  note("xyz_error_at_240s_m", err_240);
  note("z1_minus_z2_max_before_190s_m", worst_dz_before_190);
  note("z1_minus_z2_at_240s_m", dz_240);
  note("f1_over_f2_at_240s", f_ratio_240);

  // Static obstacle: detected near the paper's 49.6 s, passed above, never touched.
  ASSERT_FALSE(episodes[0].empty());
  EXPECT_NEAR(episodes[0][0].start_s, 49.6, 1.0);
  EXPECT_GT(centre_z_at_closest[0], 5.0);
  EXPECT_GT(min_body_dist[0], 1.5);
  // Moving obstacle: avoided (the detection times are reported, see controller-notes).
  ASSERT_FALSE(episodes[1].empty());
  EXPECT_GT(min_body_dist[1], 1.5);
  // V stays near the threshold: bounded as in Section 4.3.
  EXPECT_LT(V_max_total, 0.01);
  // The dead band: once d is inside, the distance row commands nothing until task 1 acts.
  EXPECT_GT(first_band_entry, 0.0);
  EXPECT_EQ(nonzero_band_cmd_before_obstacles, 0);
  EXPECT_LT(worst_band_clear, 0.005);
  EXPECT_LT(worst_g2_clear, 0.01);
  EXPECT_LT(worst_err_clear, 0.01);
  // Load share: level while rho = 1/2, leader higher with two thirds after 190 s.
  EXPECT_LT(worst_dz_before_190, 1e-3);
  EXPECT_GT(dz_240, 1.0);
  EXPECT_NEAR(f_ratio_240, 2.0, 0.04);
}

TEST(ClosedLoop, DistanceOutsideTheBandReturnsAndInsideItIsNotCommanded) {
  // Straight flight. From outside, d follows d_dot = -k1 tanh(k2 (d - d_edge)) to the edge
  // (asymptotically: the law of eq. 11 reaches the edge in infinite time); the command decays
  // monotonically. From inside, the row commands exactly nothing and d does not move.
  for (double d0 : {2.0, 6.5, 4.0}) {
    LoopConfig cfg;
    cfg.duration_s = 60.0;
    cfg.q0 << 0.0, d0 / 2, 9.0, 0.0, 0.0, -d0 / 2, 9.0, 0.0;  // side by side, reference along +y... see below
    cfg.q0 << d0 / 2, 0.0, 9.0, 0.0, -d0 / 2, 0.0, 9.0, 0.0;  // vehicle 1 ahead along +x
    cfg.reference = [](double t) { return straight(t, Vector3(0, 0, 6), Vector3(0.5, 0, 0)); };
    double prev_cmd = 1e9, band_err_45 = 1e9, d_first = -1, d_span = 0;
    bool monotone = true;
    int nonzero = 0;
    run_closed_loop(cfg, [&](const LoopSample& s) {
      const auto& tm = s.out.telemetry;
      if (std::abs(tm.d_tilde_m_s) > prev_cmd) monotone = false;
      prev_cmd = std::abs(tm.d_tilde_m_s);
      if (s.t_s >= 45.0) band_err_45 = std::min(band_err_45, std::abs(tm.distance_band_error_m));
      if (tm.d_tilde_m_s != 0.0) ++nonzero;
      if (d_first < 0) d_first = tm.d_m;
      d_span = std::max(d_span, std::abs(tm.d_m - d_first));
    });
    const std::string k = "band_d0_" + std::to_string(static_cast<int>(d0 * 10));
    note(k + "_band_error_after_45s_m", band_err_45);
    if (d0 == 4.0) {
      EXPECT_EQ(nonzero, 0);
      note(k + "_d_drift_m", d_span);
      EXPECT_LT(d_span, 1e-9);
    } else {
      EXPECT_TRUE(monotone) << d0;
      EXPECT_LT(band_err_45, 1e-6) << d0;
    }
  }
}

TEST(ClosedLoop, TwoThirdsShareLiftsTheLeadingVehicle) {
  // Hanging load model: straight flight with rho = 2/3 from the start; the leading vehicle
  // (vehicle 1) climbs until it carries two thirds. rho = 1/2 keeps the vehicles level.
  for (double rho : {2.0 / 3.0, 0.5}) {
    LoopConfig cfg;
    cfg.duration_s = 120.0;
    cfg.q0 << 2.0, 0.0, 9.0, 0.0, -2.0, 0.0, 9.0, 0.0;
    cfg.reference = [rho](double t) {
      ReferenceSample r = straight(t, Vector3(0, 0, 5.6), Vector3(0.3, 0, 0.02));
      r.rho = rho;
      return r;
    };
    double dz = 0, ratio = 0, ez = 0;
    run_closed_loop(cfg, [&](const LoopSample& s) {
      dz = s.q(2) - s.q(6);
      ratio = s.out.telemetry.f_filtered_n[0] / s.out.telemetry.f_filtered_n[1];
      ez = s.out.telemetry.altitude_error_m;
    });
    const std::string k = rho > 0.6 ? "rho_two_thirds" : "rho_half";
    note(k + "_z1_minus_z2_at_120s_m", dz);
    note(k + "_f1_over_f2_at_120s", ratio);
    note(k + "_z_error_at_120s_m", ez);
    if (rho > 0.6) {
      // The height difference that gives f1 = 2 f2 depends on d (here d = 4 m, inside the band);
      // the Section 6 run, resting on d = 5 m, needs more (see Section6FigureEightWithBothObstacles).
      EXPECT_GT(dz, 0.5);
      EXPECT_NEAR(ratio, 2.0, 0.02);
    } else {
      EXPECT_LT(std::abs(dz), 1e-6);
      EXPECT_NEAR(ratio, 1.0, 1e-6);
    }
    EXPECT_LT(std::abs(ez), 0.01);
  }
}

TEST(ClosedLoop, StaticObstacleOnThePathIsPassedWithVBounded) {
  // A straight path whose formation centre would hit the obstacle head on.
  LoopConfig cfg;
  cfg.duration_s = 150.0;
  cfg.q0 << -18.0, 0.0, 9.0, 0.0, -22.0, 0.0, 9.0, 0.0;
  const Vector3 p0(-20.0, 0.0, 9.0 - std::sqrt(16.0 - 4.0));
  cfg.reference = [p0](double t) { return straight(t, p0, Vector3(0.4, 0, 0)); };
  const Vector3 obstacle(0.0, 0.3, p0.z() + 2.0 * std::sqrt(12.0) / 3.0);
  cfg.obstacles = [obstacle](double, std::vector<ObstacleInput>* o) {
    o->resize(1);
    (*o)[0].p_world_m = obstacle;
  };
  double v_entry = -1, v_max = 0, min_centre = 1e9, min_body = 1e9, worst_late = 0, last_active = -1;
  bool was = false;
  double worst_rise = 0.0;  // V above its value at the latest activation (ideal tracking: none)
  run_closed_loop(cfg, [&](const LoopSample& s) {
    const auto& tm = s.out.telemetry;
    const bool act = tm.active_obstacles > 0;
    if (act && !was) v_entry = tm.potential_V;
    if (act) {
      worst_rise = std::max(worst_rise, tm.potential_V - v_entry);
      last_active = s.t_s;
    }
    was = act;
    v_max = std::max(v_max, tm.potential_V);
    min_centre = std::min(min_centre, (centre_of(s) - obstacle).norm());
    min_body = std::min({min_body, (s.q.segment<3>(0) - obstacle).norm(), (s.q.segment<3>(4) - obstacle).norm(),
                         (s.payload.p_world_m - obstacle).norm()});
    if (s.t_s > last_active + 30.0 && last_active > 0) worst_late = std::max(worst_late, max_abs_xyz_error(tm));
  });
  note("path_obstacle_V_max", v_max);
  note("path_obstacle_V_rise_above_entry", worst_rise);
  note("path_obstacle_min_centre_distance_m", min_centre);
  note("path_obstacle_min_body_distance_m", min_body);
  note("path_obstacle_last_active_s", last_active);
  note("path_obstacle_error_30s_after_m", worst_late);
  ASSERT_GT(last_active, 0.0);
  // Ideal tracking: V_dot = -k_V V while active (Section 4.3), so V never exceeds its entry.
  EXPECT_LE(worst_rise, 1e-12);
  EXPECT_LT(v_max, 0.0015);
  // Consistency of the potential: the centre stayed outside the level set V = V_max.
  EXPECT_GE(min_centre, std::sqrt(2.0 * std::log(1.0 / v_max)) - 1e-6);
  EXPECT_GT(min_body, 1.5);
  EXPECT_LT(worst_late, 0.01);  // and the formation gets back on the path
}

TEST(ClosedLoop, ImperfectVelocityTrackingKeepsVWithinTheSection43Bound) {
  // q_dot = 0.8 v_c + bias (v_tilde != 0). Section 4.3: V is ultimately bounded by
  // |J1 v_tilde| / k_V; with V(entry) as the other bound, V <= max(V_entry, sup |J1 v_tilde|/k_V).
  const ControllerParams p = ControllerParams::section6();
  FormationController ctrl(p);
  Vector8 q;
  q << -18.0, 0.0, 9.0, 0.0, -22.0, 0.0, 9.0, 0.0;
  KinematicFormation plant(KinematicParams{}, q, PayloadModelKind::kHanging);
  const Vector3 p0(-20.0, 0.0, 9.0 - std::sqrt(12.0));
  std::vector<ObstacleInput> obs(1);
  obs[0].p_world_m = Vector3(0.0, 0.3, p0.z() + 2.0 * std::sqrt(12.0) / 3.0);
  Vector8 bias;
  bias << 0.03, -0.02, 0.01, 0.0, 0.03, -0.02, 0.01, 0.0;
  double bound = 0.0, worst_excess = -1e9, v_entry = 0;
  bool was = false;
  int active_ticks = 0;
  for (int64_t j = 0;; ++j) {
    const int64_t k = kinematic::controller_sample_step(j, 60);
    const double t = k * 1e-3;
    if (t > 150.0) break;
    const PayloadState pay = plant.payload();
    const ControllerInput in = measured_input(plant, pay, obs, straight(t, p0, Vector3(0.4, 0, 0)));
    TaskSet ts;
    const ControllerOutput out = ctrl.tick(in, &ts);
    const Vector8 q_dot = 0.8 * out.v_c + bias;
    const double V = out.telemetry.potential_V;
    const bool act = out.telemetry.active_obstacles > 0;
    if (act && !was) v_entry = V;
    if (act) {
      ++active_ticks;
      bound = std::max(bound, std::abs(ts.J1 * (out.v_c - q_dot)) / p.k_V);
      worst_excess = std::max(worst_excess, V - std::max(v_entry, bound));
    }
    was = act;
    plant.step(q_dot, (kinematic::controller_sample_step(j + 1, 60) - k) * 1e-3);
  }
  note("imperfect_tracking_active_ticks", active_ticks);
  note("imperfect_tracking_bound_sup_J1vt_over_kV", bound);
  note("imperfect_tracking_V_minus_bound_max", worst_excess);
  ASSERT_GT(active_ticks, 0);
  EXPECT_LE(worst_excess, 0.05 * std::max(bound, p.varsigma));
}

TEST(ClosedLoop, HeadOnMovingObstacleIsAvoided) {
  // An obstacle flying at the formation along -x, at the formation centre's altitude.
  LoopConfig cfg;
  cfg.duration_s = 80.0;
  cfg.q0 << 2.0, 0.0, 9.0, 0.0, -2.0, 0.0, 9.0, 0.0;
  const Vector3 p0(0.0, 0.0, 9.0 - std::sqrt(12.0));
  cfg.reference = [p0](double t) { return straight(t, p0, Vector3(0.3, 0, 0)); };
  const Vector3 o0(40.0, 0.2, p0.z() + 2.0 * std::sqrt(12.0) / 3.0), vo(-0.5, 0, 0);
  cfg.obstacles = [o0, vo](double t, std::vector<ObstacleInput>* o) {
    o->resize(1);
    (*o)[0].p_world_m = o0 + t * vo;
    (*o)[0].v_world_m_s = vo;
  };
  double min_body = 1e9, first = -1, v_max = 0;
  run_closed_loop(cfg, [&](const LoopSample& s) {
    const Vector3 po = (*s.obstacles)[0].p_world_m;
    min_body = std::min({min_body, (s.q.segment<3>(0) - po).norm(), (s.q.segment<3>(4) - po).norm(),
                         (s.payload.p_world_m - po).norm()});
    if (first < 0 && s.out.telemetry.active_obstacles > 0) first = s.t_s;
    v_max = std::max(v_max, s.out.telemetry.potential_V);
  });
  note("head_on_first_active_s", first);
  note("head_on_min_body_distance_m", min_body);
  note("head_on_V_max", v_max);
  ASSERT_GT(first, 0.0);
  EXPECT_GT(min_body, 1.5);
  EXPECT_LT(v_max, 0.01);
}

LoopConfig swing_config(PayloadModelKind model) {
  LoopConfig cfg;
  cfg.model = model;
  cfg.kin.ground_contact = false;
  cfg.duration_s = 120.0;
  // Airborne, near the reference start, vehicle 1 ahead along +y (the reference heading at 0).
  const double h = std::sqrt(16.0 - 4.0);
  cfg.q0 << 6.0, 2.0, 2.0 + h, 0.0, 6.0, -2.0, 2.0 + h, 0.0;
  return cfg;
}

TEST(ClosedLoop, GivenSwingIsCompensatedByTheATerms) {
  // Eq. (4) with alpha(t) = 0.15 sin(1.1 t): the A_l terms of eq. (5) cancel the swing.
  // Without them (swing_feedforward off) the same run does not reach 1 cm: the test can fail.
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  double worst[2] = {0, 0};
  for (int ff = 1; ff >= 0; --ff) {
    LoopConfig cfg = swing_config(PayloadModelKind::kGivenSwing);
    cfg.params.swing_feedforward = ff == 1;
    cfg.reference = [&](double t) { return ref.sample(t); };
    cfg.swing = [](double t) { return kinematic::SwingState{0.15 * std::sin(1.1 * t), 0.165 * std::cos(1.1 * t)}; };
    run_closed_loop(cfg, [&](const LoopSample& s) {
      if (s.t_s >= 20.0) worst[ff] = std::max(worst[ff], max_abs_xyz_error(s.out.telemetry));
    });
  }
  note("given_swing_max_error_after_20s_m", worst[1]);
  note("given_swing_no_feedforward_max_error_after_20s_m", worst[0]);
  EXPECT_LT(worst[1], 0.01);
  EXPECT_GT(worst[0], 0.1);
}

TEST(ClosedLoop, PendulumPayloadAndTheSwingFeedforward) {
  // A payload that really swings (damped pendulum about the vehicle axis, excited by the
  // vehicles' velocity changes). The A_l feed-forward cancels swing velocity by moving the
  // suspension points, which pumps the swing: with ideal vehicles the loop diverges. Without it
  // the loop is stable when the swing damping exceeds k_x1 k_x2 = 0.356 1/s (payload position
  // feedback otherwise acts as negative damping on the swing).
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  struct Case {
    bool ff;
    double damping;
  } cases[] = {{true, 0.5}, {false, 0.5}, {false, 0.2}};
  double worst_err[3] = {0, 0, 0}, worst_alpha[3] = {0, 0, 0}, early[3] = {0, 0, 0}, late[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    LoopConfig cfg = swing_config(PayloadModelKind::kPendulum);
    cfg.params.swing_feedforward = cases[c].ff;
    cfg.kin.pendulum_damping_1_s = cases[c].damping;
    cfg.duration_s = 90.0;
    cfg.reference = [&](double t) { return ref.sample(t); };
    run_closed_loop(cfg, [&](const LoopSample& s) {
      if (s.t_s >= 20.0) worst_err[c] = std::max(worst_err[c], max_abs_xyz_error(s.out.telemetry));
      const double a = std::abs(s.out.telemetry.alpha_rad);
      worst_alpha[c] = std::max(worst_alpha[c], a);
      if (s.t_s >= 20.0 && s.t_s < 30.0) early[c] = std::max(early[c], a);
      if (s.t_s >= 80.0) late[c] = std::max(late[c], a);
    });
  }
  note("pendulum_ff_on_damping_0.5_max_alpha_rad", worst_alpha[0]);
  note("pendulum_ff_off_damping_0.5_max_error_after_20s_m", worst_err[1]);
  note("pendulum_ff_off_damping_0.5_max_alpha_rad", worst_alpha[1]);
  note("pendulum_ff_off_damping_0.5_alpha_amplitude_20_30s_rad", early[1]);
  note("pendulum_ff_off_damping_0.5_alpha_amplitude_80_90s_rad", late[1]);
  note("pendulum_ff_off_damping_0.2_alpha_amplitude_20_30s_rad", early[2]);
  note("pendulum_ff_off_damping_0.2_alpha_amplitude_80_90s_rad", late[2]);
  EXPECT_GT(worst_alpha[0], 1.0);     // diverges with the feed-forward
  EXPECT_LT(worst_err[1], 0.01);      // stable and tracked without it
  EXPECT_LT(worst_alpha[1], 0.05);
  EXPECT_GT(late[2], 2.0 * early[2]);  // negative net damping below 0.356 1/s: the swing grows
}

TEST(ClosedLoop, SwingDampingOutweighsTask3sNegativeDamping) {
  // The same pendulum payload with a swing damping of 0.2 1/s, below the k_x1 k_x2 = 0.356 1/s
  // that task 3's position feedback takes away: without the swing-damping term the swing
  // grows (the last case of the test above); with k_swing = 0.3 1/s and the scenarios' 60-sample
  // mean the suspension points follow the swing, which then stays small while the payload stays
  // tracked.
  const FigureEightReference ref({}, RhoSchedule{0.5, 0.5, 190.0});
  const double k_swing[2] = {0.0, 0.3};
  double early[2] = {0, 0}, late[2] = {0, 0}, worst_err[2] = {0, 0};
  for (int c = 0; c < 2; ++c) {
    LoopConfig cfg = swing_config(PayloadModelKind::kPendulum);
    cfg.params.swing_feedforward = false;
    cfg.params.k_swing_1_s = k_swing[c];
    cfg.params.swing_mean_samples = 60;
    cfg.kin.pendulum_damping_1_s = 0.2;
    cfg.duration_s = 90.0;
    cfg.reference = [&](double t) { return ref.sample(t); };
    run_closed_loop(cfg, [&](const LoopSample& s) {
      const double a = std::abs(s.out.telemetry.alpha_rad);
      if (s.t_s >= 20.0 && s.t_s < 30.0) early[c] = std::max(early[c], a);
      if (s.t_s >= 80.0) late[c] = std::max(late[c], a);
      if (s.t_s >= 80.0) worst_err[c] = std::max(worst_err[c], max_abs_xyz_error(s.out.telemetry));
    });
  }
  note("pendulum_damping_0.2_no_swing_damping_alpha_20_30s_rad", early[0]);
  note("pendulum_damping_0.2_no_swing_damping_alpha_80_90s_rad", late[0]);
  note("pendulum_damping_0.2_k_swing_0.3_alpha_20_30s_rad", early[1]);
  note("pendulum_damping_0.2_k_swing_0.3_alpha_80_90s_rad", late[1]);
  note("pendulum_damping_0.2_k_swing_0.3_max_error_80_90s_m", worst_err[1]);
  EXPECT_GT(late[0], 2.0 * early[0]);  // the swing grows without the term (to 0.24 rad)
  EXPECT_LT(late[1], 0.01);            // and stays below 0.6 deg with it
  EXPECT_LT(late[1], 0.1 * late[0]);
  EXPECT_LT(worst_err[1], 0.05);
}

}  // namespace
}  // namespace tandem::test
