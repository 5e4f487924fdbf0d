// TrackFusion: every declared source fused by (source, track); each malformed sample rejected
// by its first failing cause and counted; a rejected sample changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tandem/controller/track_fusion.hpp"

using namespace tandem::controller;

namespace {

constexpr int64_t kS = 1'000'000'000;

TrackObservation track(uint32_t source, uint32_t id, double x, int64_t stamp_ns, int64_t valid_ns = kS) {
  TrackObservation t;
  t.source_id = source;
  t.track_id = id;
  t.p_world_m = Eigen::Vector3d(x, 0, 5);
  t.stamp_ns = stamp_ns;
  t.valid_from_ns = stamp_ns;
  t.valid_until_ns = stamp_ns + valid_ns;
  return t;
}

TrackFusion fusion() {
  TrackSourceRule scripted{.source_id = 1};
  TrackSourceRule external{.source_id = 7,
                           .max_age_ns = kS / 2,
                           .bounds = std::make_pair(Eigen::Vector3d(-50, -50, -1), Eigen::Vector3d(50, 50, 60))};
  return TrackFusion({scripted, external}, 0);
}

std::vector<ObstacleInput> picture(TrackFusion& f, int64_t now) {
  std::vector<ObstacleInput> out;
  f.obstacles_at(now, now, out);
  return out;
}

}  // namespace

TEST(TrackFusion, SetsAndSinglesOfEverySourceFuseByKeyInOrder) {
  TrackFusion f = fusion();
  f.accept_set(7, {track(7, 2, 2.0, 0), track(7, 1, 1.0, 0)}, 0, 0);
  f.accept_set(1, {track(1, 5, 5.0, 0)}, 0, 0);
  f.accept_single(track(7, 3, 3.0, 0), 0, 0);
  std::vector<ObstacleInput> out;
  std::vector<std::pair<uint32_t, uint32_t>> keys;
  f.obstacles_at(0, 0, out, &keys);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys, (std::vector<std::pair<uint32_t, uint32_t>>{{1, 5}, {7, 1}, {7, 2}, {7, 3}}));
  // A new set of source 7 replaces its set-borne tracks, not its single updates.
  f.accept_set(7, {track(7, 4, 4.0, 0)}, 0, 0);
  f.obstacles_at(0, 0, out, &keys);
  EXPECT_EQ(keys, (std::vector<std::pair<uint32_t, uint32_t>>{{1, 5}, {7, 3}, {7, 4}}));
}

TEST(TrackFusion, ExtrapolatesAtVelocityAndDropsExpiredTracks) {
  TrackFusion f = fusion();
  TrackObservation t = track(1, 1, 1.0, 0, kS);
  t.v_world_m_s = Eigen::Vector3d(2.0, 0, 0);
  f.accept_single(t, 0, 0);
  auto out = picture(f, kS / 4);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].p_world_m.x(), 1.5);
  EXPECT_TRUE(picture(f, 2 * kS).empty());  // past valid_until
}

TEST(TrackFusion, EachBadSampleIsCountedByItsCauseAndChangesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  TrackFusion clean = fusion(), dirty = fusion();
  const int64_t now = 10 * kS;
  const TrackObservation good = track(7, 1, 1.0, now);
  clean.accept_single(good, now, now);
  dirty.accept_single(good, now, now);
  TrackObservation bad_nan = track(7, 2, nan, now), bad_inf = track(7, 3, 1.0, now);
  bad_inf.v_world_m_s.y() = inf;
  TrackObservation bad_varsigma = track(7, 4, 1.0, now);
  bad_varsigma.varsigma = nan;
  const TrackObservation huge = track(7, 5, 1e12, now);
  const TrackObservation future = track(7, 6, 1.0, now + kS);
  const TrackObservation old = track(7, 7, 1.0, now - kS, 5 * kS);      // older than 0.5 s
  const TrackObservation expired = track(7, 8, 1.0, now - 2 * kS, kS);  // past valid_until
  const TrackObservation stranger = track(99, 9, 1.0, now);
  for (const auto& t : {bad_nan, bad_inf, bad_varsigma, huge, future, old, expired, stranger}) dirty.accept_single(t, now, now);
  // A set of source 7 carrying a track of source 1 is not source 1's.
  dirty.accept_set(7, {good, track(1, 10, 1.0, now)}, now, now);
  const auto& c = dirty.rejected();
  EXPECT_EQ(c[static_cast<std::size_t>(TrackReject::NonFinite)], 3u);
  EXPECT_EQ(c[static_cast<std::size_t>(TrackReject::OutOfBounds)], 1u);
  EXPECT_EQ(c[static_cast<std::size_t>(TrackReject::FutureStamp)], 1u);
  EXPECT_EQ(c[static_cast<std::size_t>(TrackReject::Stale)], 2u);
  EXPECT_EQ(c[static_cast<std::size_t>(TrackReject::UndeclaredSource)], 2u);
  clean.accept_set(7, {good}, now, now);
  const auto a = picture(clean, now), b = picture(dirty, now);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].p_world_m, b[i].p_world_m);
}

TEST(TrackFusion, LiveSourcesUseTheWallClockAndTolerateSkew) {
  TrackSourceRule live{.source_id = 7, .wall_clock = true, .max_age_ns = kS / 2};
  TrackFusion f({live}, kS / 10);
  const int64_t wall = 1'700'000'000 * kS, run = 3 * kS;
  f.accept_single(track(7, 1, 1.0, wall + kS / 20), run, wall);  // 50 ms ahead: within the skew
  EXPECT_EQ(f.rejected()[static_cast<std::size_t>(TrackReject::FutureStamp)], 0u);
  std::vector<ObstacleInput> out;
  f.obstacles_at(run, wall + kS / 10, out);
  EXPECT_EQ(out.size(), 1u);
  f.accept_single(track(7, 2, 1.0, wall + kS), run, wall);  // 1 s ahead
  EXPECT_EQ(f.rejected()[static_cast<std::size_t>(TrackReject::FutureStamp)], 1u);
}

// Stamps and validity come from the wire: extreme values neither overflow (UBSan in the fuzz
// build, tests/fuzz/regressions/track_fusion) nor hand the controller a non-finite obstacle.
TEST(TrackFusion, ExtremeStampsAndVelocitiesStayFinite) {
  TrackFusion f = fusion();
  TrackObservation old = track(1, 1, 0.0, std::numeric_limits<int64_t>::min() + 5);
  old.valid_from_ns = old.stamp_ns;
  old.valid_until_ns = std::numeric_limits<int64_t>::max();
  old.v_world_m_s = Eigen::Vector3d(1e300, 0, 0);  // finite, but 1e300 m/s for 292 years is not
  f.accept_single(old, 10 * kS, 10 * kS);
  f.accept_single(track(1, 2, 3.0, 10 * kS), 10 * kS, 10 * kS);
  const auto out = picture(f, 10 * kS);
  ASSERT_EQ(out.size(), 1u);  // the one that extrapolates beyond double's range is left out
  EXPECT_TRUE(out[0].p_world_m.allFinite());
  EXPECT_EQ(out[0].p_world_m.x(), 3.0);
}
