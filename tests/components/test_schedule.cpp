#include <gtest/gtest.h>

#include "tandem/runtime/schedule.hpp"

using tandem::runtime::Schedule;

TEST(Schedule, SixtyHertzFallsOnIntegerSteps) {
  const Schedule s = Schedule::at_rate(60);
  EXPECT_EQ(s.step_of(0), 0u);
  EXPECT_EQ(s.step_of(1), 16u);
  EXPECT_EQ(s.step_of(2), 33u);
  EXPECT_EQ(s.step_of(3), 50u);
  EXPECT_EQ(s.step_of(60), 1000u);
}

TEST(Schedule, LatestAtOrBeforeMatchesBruteForce) {
  for (uint32_t rate : {1u, 7u, 20u, 60u, 333u, 1000u}) {
    for (uint64_t offset : {0u, 1u, 5u}) {
      const Schedule s = Schedule::at_rate(rate, offset);
      std::optional<uint64_t> expected;
      uint64_t j = 0;
      for (int64_t k = 0; k < 5000; ++k) {
        while (s.step_of(j) <= static_cast<uint64_t>(k)) expected = s.step_of(j++);
        ASSERT_EQ(s.latest_at_or_before(k), expected) << "rate " << rate << " offset " << offset << " k " << k;
        ASSERT_EQ(s.contains(static_cast<uint64_t>(k)), expected && *expected == static_cast<uint64_t>(k));
      }
    }
  }
}

TEST(Schedule, OnceAndNegative) {
  const Schedule once = Schedule::once_at(0);
  EXPECT_EQ(once.latest_at_or_before(12345), 0u);
  EXPECT_FALSE(Schedule::at_rate(60, 1).latest_at_or_before(0).has_value());
  EXPECT_FALSE(Schedule::every_step().latest_at_or_before(-1).has_value());
}
