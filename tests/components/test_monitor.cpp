// The monitor's detection log: task-1 activations grouped into detections; and its log of the
// controller's ticks without fresh inputs (async failsafe), in episodes.
#include <gtest/gtest.h>

#include <cmath>

#include "monitor.hpp"

using tandem::shells::DetectionLog;
using tandem::shells::InputsMissingLog;

namespace {
constexpr double kPeriodS = 1.0 / 60.0;
}

TEST(DetectionLog, ChatteringAtTheBoundaryIsOneDetection) {
  DetectionLog log(1.0, kPeriodS);
  // Active on every third sample from t = 10 s to 12 s: the potential flickering around zero.
  int active_samples = 0;
  for (int j = 0; j < 60 * 20; ++j) {
    const double t = j * kPeriodS;
    const bool active = t >= 10.0 && t <= 12.0 && j % 3 == 0;
    active_samples += active;
    log.observe(t, active, 3.7 - 0.001 * j, 1, 2);
  }
  ASSERT_EQ(log.detections().size(), 1u);
  const auto& d = log.detections()[0];
  EXPECT_GE(d.t_s, 10.0);
  EXPECT_LT(d.t_s, 10.0 + 3 * kPeriodS);
  EXPECT_LE(d.t_last_active_s, 12.0);
  EXPECT_GT(d.t_last_active_s, 12.0 - 3 * kPeriodS);
  EXPECT_NEAR(d.active_s, active_samples * kPeriodS, 1e-9);
  EXPECT_EQ(d.source_id, 1u);
  EXPECT_EQ(d.track_id, 2u);
  EXPECT_NEAR(d.distance_m, 3.7 - 0.001 * std::round(d.t_s / kPeriodS), 1e-9);
}

TEST(DetectionLog, AGapLongerThanTheHoldStartsANewDetection) {
  DetectionLog log(1.0, kPeriodS);
  // Active in [5, 6] s, silent 0.5 s, active [6.5, 7] s (same detection); silent 1.5 s, active
  // [8.5, 9] s on another track (a new detection).
  for (int j = 0; j < 60 * 12; ++j) {
    const double t = j * kPeriodS;
    const bool a1 = t >= 5.0 && t <= 6.0, a2 = t >= 6.5 && t <= 7.0, a3 = t >= 8.5 && t <= 9.0;
    log.observe(t, a1 || a2 || a3, 3.0, 1, a3 ? 7 : 1);
  }
  ASSERT_EQ(log.detections().size(), 2u);
  EXPECT_NEAR(log.detections()[0].t_s, 5.0, kPeriodS);
  EXPECT_NEAR(log.detections()[0].t_last_active_s, 7.0, kPeriodS);
  EXPECT_EQ(log.detections()[0].track_id, 1u);
  EXPECT_NEAR(log.detections()[1].t_s, 8.5, kPeriodS);
  EXPECT_EQ(log.detections()[1].track_id, 7u);
  const auto j = log.to_json();
  ASSERT_EQ(j.size(), 2u);
  EXPECT_DOUBLE_EQ(j[1].at("t_s").get<double>(), log.detections()[1].t_s);
  EXPECT_NEAR(j[0].at("active_s").get<double>(), 1.5, 3 * kPeriodS);
}

TEST(DetectionLog, NeverActiveIsEmpty) {
  DetectionLog log(1.0, kPeriodS);
  for (int j = 0; j < 600; ++j) log.observe(j * kPeriodS, false, 10.0, 1, 1);
  EXPECT_TRUE(log.detections().empty());
  EXPECT_TRUE(log.to_json().is_array());
  EXPECT_TRUE(log.to_json().empty());
}

TEST(InputsMissingLog, FlaggedTelemetryFormsEpisodesAndARestartedControllerCountsAgain) {
  InputsMissingLog log;
  // The controller counts 3 ticks at start-up without a sample of ours (flag seen on 2 of them:
  // the monitor sees the latest telemetry only), then 30 ticks of a stalled physics process
  // from t = 9 s; then it is killed and restarted, and its new count starts from 0 with 4 more.
  uint64_t count = 0;
  for (int j = 0; j < 60 * 12; ++j) {
    const double t = j * kPeriodS;
    const bool start = j == 1 || j == 3, stall = t >= 9.0 && t < 9.5;
    if (start) count += j == 1 ? 1 : 2;
    if (stall) ++count;
    log.observe(t, start || stall, count);
  }
  count = 0;
  for (int j = 60 * 12; j < 60 * 14; ++j) {
    const bool missing = j >= 60 * 13 && j < 60 * 13 + 4;
    if (missing) ++count;
    log.observe(j * kPeriodS, missing, count);
  }
  ASSERT_EQ(log.episodes().size(), 4u);
  EXPECT_EQ(log.episodes()[0].ticks, 1u);
  EXPECT_EQ(log.episodes()[1].ticks, 2u);
  EXPECT_NEAR(log.episodes()[2].t_s, 9.0, kPeriodS);
  EXPECT_NEAR(log.episodes()[2].t_last_s, 9.5, 2 * kPeriodS);
  EXPECT_EQ(log.episodes()[2].ticks, 30u);
  EXPECT_NEAR(log.episodes()[3].t_s, 13.0, kPeriodS);
  EXPECT_EQ(log.episodes()[3].ticks, 4u);
  EXPECT_EQ(log.total(), 37u);  // the largest count alone (33) would miss the restarted controller's
  const auto json = log.to_json();
  ASSERT_EQ(json.size(), 4u);
  EXPECT_EQ(json[2].at("ticks").get<uint64_t>(), 30u);
  EXPECT_DOUBLE_EQ(json[2].at("t_s").get<double>(), log.episodes()[2].t_s);
}

TEST(SignalRange, EmptyIsNullAndValuesGiveTheirExtremes) {
  tandem::shells::SignalRange r;
  EXPECT_TRUE(r.to_json().is_null());
  for (double x : {4.0, -2.5, 7.25, 0.0}) r.add(x);
  EXPECT_EQ(r.n, 4u);
  EXPECT_EQ(r.to_json()["min"].get<double>(), -2.5);
  EXPECT_EQ(r.to_json()["max"].get<double>(), 7.25);
  tandem::shells::SignalRange one;
  one.add(3.0);  // a first sample sets both ends, whatever the initial values
  EXPECT_EQ(one.to_json()["min"].get<double>(), 3.0);
  EXPECT_EQ(one.to_json()["max"].get<double>(), 3.0);
}

// ---- Flight-fidelity figures (fidelity.hpp): each window on synthetic samples whose answer is
// known in closed form.
namespace {
using tandem::shells::Box;
using tandem::shells::FidelityMetrics;
using tandem::shells::FidelitySample;
using tandem::shells::FidelitySettings;

FidelitySettings figure_eight_like() {
  FidelitySettings s;
  s.duration_s = 100.0;
  s.wind_change_times_s = {30.0, 50.0};
  s.wind_stop_times_s = {50.0};
  s.rho_phases = {{0.0, 0.5}, {80.0, 2.0 / 3.0}};
  return s;
}
/// A calm, well-tracked sample at time t (d in the band, no task 1, no wind).
FidelitySample calm_sample(double t) {
  FidelitySample f;
  f.t_s = t;
  f.d_m = 4.0;
  f.have_commands = true;
  f.share_f1 = 0.5;
  f.rho = t >= 80.0 ? 2.0 / 3.0 : 0.5;
  f.ref_v_m_s = Eigen::Vector3d(1, 0, 0);
  return f;
}
}  // namespace

TEST(FidelityMetrics, BandFractionCountsTheToleranceAndSkipsTask1EpisodesAndTheirSettling) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  int eligible = 0, inside = 0;
  for (int j = 0; j < 6000; ++j) {
    const double t = j * kPeriodS;
    FidelitySample f = calm_sample(t);
    // d: 5.04 (inside by the 5 cm tolerance) on even samples, 5.06 (outside) on odd ones.
    f.d_m = j % 2 ? 5.06 : 5.04;
    // Task 1 active in [40, 42) s: excluded together with the 10 s after its last active sample.
    f.task1_active = t >= 40.0 && t < 42.0;
    m.observe(f);
    const bool last_active_before = t >= 40.0 && t < 42.0 + 10.0 - 1e-9;
    if (t >= 20.0 && !last_active_before) {
      ++eligible;
      inside += j % 2 == 0;
    }
  }
  EXPECT_NEAR(static_cast<double>(m.band_samples()), eligible, 2.0);
  EXPECT_NEAR(m.band_fraction(), static_cast<double>(inside) / eligible, 1e-3);
  EXPECT_NEAR(m.band_fraction(), 0.5, 1e-3);
  EXPECT_DOUBLE_EQ(m.to_json()["distance_band"]["tolerance_m"].get<double>(), 0.05);
}

TEST(FidelityMetrics, EmptyWindowsAreNullNotZero) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  for (int j = 0; j < 600; ++j) m.observe(calm_sample(j * kPeriodS));  // 10 s: nothing after 20 s
  const auto j = m.to_json();
  EXPECT_TRUE(j["distance_band"]["fraction_inside"].is_null());
  EXPECT_EQ(j["distance_band"]["samples"].get<uint64_t>(), 0u);
  EXPECT_TRUE(std::isnan(m.band_fraction()));
  EXPECT_TRUE(j["velocity_tracking_rms"]["vehicle_1"]["after_settling"].is_null());
  EXPECT_TRUE(j["load_share_calm"][0]["mean_error"].is_null());
  EXPECT_TRUE(j["wind_recovery"][0]["payload_xy_rms_m"].is_null());
  EXPECT_TRUE(j["buildings"].is_null());  // no buildings in the scenario
}

TEST(FidelityMetrics, VelocityTrackingRmsPerVehicleAxisAndWindow) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  for (int j = 0; j < 6000; ++j) {
    const double t = j * kPeriodS;
    FidelitySample f = calm_sample(t);
    // Windy up to and including the sample at 50 s, so that calm air (10 s after the last windy
    // sample) starts exactly where the wind-step window [50, 60) ends.
    f.wind_on_any_body = t >= 30.0 && t < 50.0 + 0.5 * kPeriodS;
    // Vehicle 1: x error alternating +-0.2 (rms 0.2) inside the wind-step windows [30, 40) and
    // [50, 60), +-0.01 elsewhere; vehicle 2 a constant psi_dot error of 0.05 rad/s.
    const bool step_window = (t >= 30.0 && t < 40.0) || (t >= 50.0 && t < 60.0);
    const double ex = (j % 2 ? 1.0 : -1.0) * (step_window ? 0.2 : 0.01);
    f.v_cmd[0] = Eigen::Vector4d(1.0 + ex, 0, 0, 0);
    f.v_actual[0] = Eigen::Vector4d(1.0, 0, 0, 0);
    f.v_cmd[1] = Eigen::Vector4d(0, 0, 0, 0.05);
    // Turning only in [70, 75): reference turn rate 0.2 rad/s (v = [1, 0], a = [0, 0.2]).
    if (t >= 70.0 && t < 75.0) f.ref_a_m_s2 = Eigen::Vector3d(0, 0.2, 0);
    m.observe(f);
  }
  const auto& ws = m.velocity_rms(0, FidelityMetrics::kWindSteps);
  EXPECT_NEAR(ws.rms(0), 0.2, 1e-12);
  EXPECT_NEAR(static_cast<double>(ws.n), 20.0 * 60, 2.0);
  EXPECT_NEAR(ws.rms(1), 0.0, 1e-15);
  // Calm: 20 s..30 s and from 60 s (10 s after the wind stopped) on; never inside the wind.
  const auto& calm = m.velocity_rms(0, FidelityMetrics::kCalm);
  EXPECT_NEAR(calm.rms(0), 0.01, 1e-12);
  EXPECT_NEAR(static_cast<double>(calm.n), (10.0 + 20.0 + 10.0) * 60, 3.0);  // [20,30), [60,80), [90,100)
  EXPECT_NEAR(m.velocity_rms(0, FidelityMetrics::kTurns).n, 5.0 * 60, 2.0);
  EXPECT_NEAR(m.velocity_rms(1, FidelityMetrics::kAfterSettling).rms(3), 0.05, 1e-12);
  EXPECT_NEAR(m.to_json()["velocity_tracking_rms"]["vehicle_2"]["calm"]["psi_dot_rad_s"].get<double>(), 0.05, 1e-12);
}

TEST(FidelityMetrics, ShareErrorPerRhoPhaseInCalmAirFromTheSettlingOn) {
  FidelitySettings k = figure_eight_like();
  k.k_gamma1_1_rad_s = 0.01;
  FidelityMetrics m(k);
  for (int j = 0; j < 6000; ++j) {
    const double t = j * kPeriodS;
    FidelitySample f = calm_sample(t);
    f.wind_on_any_body = t >= 30.0 && t < 50.0;
    // Phase 1: 0.48 in calm air (inside the 0.03 tolerance from the first calm sample at 20 s),
    // 0.2 in the wind and the 10 s after it (must not count).
    // Phase 2 (rho 2/3 from 80 s): a ramp from 0.5 that enters the tolerance (0.6367) at 92 s,
    // then 0.65; gamma1 falls by 0.01 rad/s (the law's bound) from the step to the settling.
    if (t < 80.0) {
      f.share_f1 = f.wind_on_any_body ? 0.2 : 0.48;
    } else {
      f.share_f1 = t < 92.0 ? 0.5 + (t - 80.0) * (0.6367 - 0.5) / 12.0 : 0.65;
      f.gamma1_rad = -0.01 * std::min(t - 80.0, 12.0);
    }
    m.observe(f);
  }
  const auto j = m.to_json()["load_share_calm"];
  ASSERT_EQ(j.size(), 2u);
  EXPECT_NEAR(j[0]["settle_s"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(j[0]["mean_share_f1"].get<double>(), 0.48, 1e-9);
  EXPECT_NEAR(j[0]["mean_error"].get<double>(), -0.02, 1e-9);
  EXPECT_NEAR(j[0]["rms_error"].get<double>(), 0.02, 1e-9);
  // Calm air of phase 1: [20, 30) and [60, 80) (10 s after the wind).
  EXPECT_NEAR(static_cast<double>(j[0]["calm_samples"].get<uint64_t>()), 30.0 * 60, 2.0);
  EXPECT_NEAR(j[1]["settle_s"].get<double>(), 12.0, 2.0 * kPeriodS);
  EXPECT_NEAR(j[1]["gamma1_change_to_settle_rad"].get<double>(), -0.12, 0.001);
  EXPECT_NEAR(j[1]["law_min_settle_s"].get<double>(), 12.0, 0.1);
  // Only the samples from the settling on: the ramp before it does not bias the mean.
  EXPECT_NEAR(j[1]["mean_error"].get<double>(), 0.65 - 2.0 / 3.0, 2e-4);
  EXPECT_NEAR(static_cast<double>(j[1]["calm_samples"].get<uint64_t>()), 8.0 * 60, 2.0);
}

TEST(FidelityMetrics, ShareThatTouchesTheToleranceOnceAndDriftsAwayShowsInTheFraction) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  for (int j = 0; j < 6000; ++j) {
    const double t = j * kPeriodS;
    FidelitySample f = calm_sample(t);
    // Phase 2 (from 80 s): 0.64 (inside 0.03 of 2/3) for 2 s only, then 0.55 (0.117 off).
    if (t >= 80.0) f.share_f1 = t < 82.0 ? 0.64 : 0.55;
    m.observe(f);
  }
  const auto j = m.to_json()["load_share_calm"][1];
  EXPECT_NEAR(j["settle_s"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["fraction_within_tolerance"].get<double>(), 2.0 / 20.0, 2.0 / 1200.0);
  EXPECT_LT(j["mean_error"].get<double>(), -0.03);  // the drift is not averaged away either
  EXPECT_NEAR(m.to_json()["load_share_calm"][0]["fraction_within_tolerance"].get<double>(), 1.0, 1e-12);
}

TEST(FidelityMetrics, ShareThatNeverSettlesHasNoFigures) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  for (int j = 0; j < 6000; ++j) {
    FidelitySample f = calm_sample(j * kPeriodS);
    f.share_f1 = 0.4;  // 0.1 off rho 0.5, and 0.27 off 2/3: never inside the tolerance
    m.observe(f);
  }
  const auto j = m.to_json()["load_share_calm"];
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(j[i]["settle_s"].is_null());
    EXPECT_TRUE(j[i]["mean_error"].is_null());
    EXPECT_EQ(j[i]["calm_samples"].get<uint64_t>(), 0u);
    EXPECT_TRUE(j[i]["fraction_within_tolerance"].is_null());
  }
}

TEST(FidelityMetrics, PayloadXyRmsInTheThirtySecondsAfterTheWindStops) {
  FidelitySettings k = figure_eight_like();
  FidelityMetrics m(k);
  for (int j = 0; j < 6000; ++j) {
    const double t = j * kPeriodS;
    FidelitySample f = calm_sample(t);
    // x error 3, y error 4 (|e_xy| = 5) in [50, 80); 100 elsewhere (must not count); z ignored.
    f.payload_error_m = (t >= 50.0 && t < 80.0) ? Eigen::Vector3d(3, 4, 7) : Eigen::Vector3d(100, 0, 0);
    m.observe(f);
  }
  const auto r = m.to_json()["wind_recovery"];
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0]["t_wind_stop_s"].get<double>(), 50.0, 1e-12);
  EXPECT_NEAR(r[0]["payload_xy_rms_m"].get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(static_cast<double>(r[0]["samples"].get<uint64_t>()), 30.0 * 60, 2.0);
}

TEST(FidelityMetrics, SignedDistanceToABoxOutsideOnAndInside) {
  const Box b{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 20, 5)};
  EXPECT_NEAR(tandem::shells::signed_distance_to_box(Eigen::Vector3d(13, 24, 2), b), 5.0, 1e-12);  // 3-4-5 corner
  EXPECT_NEAR(tandem::shells::signed_distance_to_box(Eigen::Vector3d(5, 10, 7), b), 2.0, 1e-12);   // above the roof
  EXPECT_NEAR(tandem::shells::signed_distance_to_box(Eigen::Vector3d(10, 5, 1), b), 0.0, 1e-12);   // on a wall
  EXPECT_NEAR(tandem::shells::signed_distance_to_box(Eigen::Vector3d(9, 10, 2.5), b), -1.0, 1e-12);  // inside
}

TEST(FidelityMetrics, MinimumClearanceNamesTheBodyAndCountsSamplesInside) {
  FidelitySettings k = figure_eight_like();
  k.buildings = {Box{Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(10, 20, 10)}};
  FidelityMetrics m(k);
  for (int j = 0; j < 100; ++j) {
    FidelitySample f = calm_sample(j * kPeriodS);
    // Vehicles 3 m and 4 m from the wall x = 10; cable 2's second node approaches to 0.5 m at
    // sample 50 and enters the building (0.2 m deep) at sample 60 only.
    f.bodies = {Eigen::Vector3d(13, 15, 5), Eigen::Vector3d(14, 15, 5), Eigen::Vector3d(12, 15, 1)};
    f.nodes_per_cable = 2;
    const double node_x = j == 60 ? 9.8 : (j == 50 ? 10.5 : 11.0);
    for (int n = 0; n < 4; ++n) f.bodies.push_back(Eigen::Vector3d(n == 3 ? node_x : 11.5, 15, 3));
    m.observe(f);
  }
  const auto b = m.to_json()["buildings"];
  EXPECT_NEAR(b["min_clearance_m"].get<double>(), -0.2, 1e-12);
  EXPECT_EQ(b["body_of_min"].get<std::string>(), "cable_2_node_2");
  EXPECT_EQ(b["samples_with_a_body_inside"].get<uint64_t>(), 1u);
  EXPECT_NEAR(b["t_of_min_s"].get<double>(), 60 * kPeriodS, 1e-12);
  EXPECT_NEAR(b["min_clearance_by_body_m"]["vehicles_rotor_disc"].get<double>(), 3.0, 1e-12);  // no radius set
  EXPECT_NEAR(b["min_clearance_by_body_m"]["payload"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(b["min_clearance_by_body_m"]["cable_nodes"].get<double>(), -0.2, 1e-12);
}

TEST(FidelityMetrics, VehiclesAreCheckedWithTheirRotorDisc) {
  FidelitySettings k = figure_eight_like();
  k.buildings = {Box{Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(10, 20, 10)}};
  k.vehicle_radius_m = 0.775;
  FidelityMetrics m(k);
  for (int j = 0; j < 10; ++j) {
    FidelitySample f = calm_sample(j * kPeriodS);
    // Vehicle 1's CG 0.5 m from the wall x = 10: outside as a point, but its 0.775 m rotor disc
    // reaches 0.275 m into the building. The payload and the nodes are far away.
    f.bodies = {Eigen::Vector3d(10.5, 15, 5), Eigen::Vector3d(14, 15, 5), Eigen::Vector3d(12, 15, 1)};
    m.observe(f);
  }
  const auto b = m.to_json()["buildings"];
  EXPECT_NEAR(b["min_clearance_m"].get<double>(), 0.5 - 0.775, 1e-12);
  EXPECT_EQ(b["body_of_min"].get<std::string>(), "vehicle_1");
  EXPECT_EQ(b["samples_with_a_body_inside"].get<uint64_t>(), 10u);
  EXPECT_NEAR(b["min_clearance_by_body_m"]["vehicles_rotor_disc"].get<double>(), 0.5 - 0.775, 1e-12);
  EXPECT_TRUE(b["min_clearance_by_body_m"]["cable_nodes"].is_null());  // no shape frame
}
