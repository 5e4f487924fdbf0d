// Determinism: the same inputs give bit-identical states (two independent models, stepped
// in turn), and the digest sees a change in the last bit of an input.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cable_test_support.hpp"

namespace tandem::cable::test {
namespace {

// A run that touches every force: the paper's start on the ground, both joints lifting at
// 0.5 m/s and drifting sideways, the paper's wind from 1 s on, a shelter box over part of
// the cable. Returns the per-step digests.
std::vector<uint64_t> lift_off_run(double joint_nudge_m) {
  CableModel model(table1());
  const std::array<Eigen::Vector3d, kCableCount> j0 = {Eigen::Vector3d(7.0, 2.0, 0.05),
                                                       Eigen::Vector3d(5.0, 2.0, 0.05)};
  CableState s = resting_on_ground(model, j0, Eigen::Vector2d(6.0, 2.0));
  WindField wind;
  wind.windows.push_back({1'000'000'000, 100'000'000'000, Eigen::Vector3d(5.5, 0.0, 0.0)});
  wind.shelters.push_back({Eigen::Vector3d(5.5, -10.0, -1.0), Eigen::Vector3d(6.5, 10.0, 1.0), 0.3});
  const Eigen::Vector3d v(0.1, -0.05, 0.5);
  std::vector<uint64_t> digests;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 1e-3;
    JointStates js;
    for (int c = 0; c < kCableCount; ++c) js[c] = PointState{j0[c] + v * t, v};
    js[0].p_world_m.x() += joint_nudge_m;
    model.step(s, js, wind, k * kDtNs, kDtNs);
    digests.push_back(digest(s));
  }
  return digests;
}

TEST(CableDeterminism, SameInputsGiveBitIdenticalStates) {
  const std::vector<uint64_t> a = lift_off_run(0.0);
  const std::vector<uint64_t> b = lift_off_run(0.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "first difference at step " << k;

  // One ulp of one joint coordinate changes the trajectory's digest.
  const std::vector<uint64_t> c = lift_off_run(std::nextafter(7.0, 8.0) - 7.0);
  EXPECT_NE(a.back(), c.back());
}

TEST(CableDeterminism, DigestCoversEveryNumberOfTheState) {
  CableState s = CableState::zeros(39);
  const uint64_t base = digest(s);
  for (Eigen::Index i = 0; i < s.flat.size(); ++i) {
    CableState t = s;
    t.flat[i] = -0.0;  // a sign bit only
    ASSERT_NE(digest(t), base) << "index " << i;
  }
}

}  // namespace
}  // namespace tandem::cable::test
