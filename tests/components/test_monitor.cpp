// The monitor's detection log: task-1 activations grouped into detections.
#include <gtest/gtest.h>

#include <cmath>

#include "monitor.hpp"

using tandem::shells::DetectionLog;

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
