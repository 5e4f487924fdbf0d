// The bounded teardown (bounded_close.hpp): a close that returns in time is waited for and
// nothing is said; one that hangs ends the process with the run's exit code after the bound,
// with a warning naming what did not close.
#include <gtest/gtest.h>

#include <iostream>
#include <thread>

#include "bounded_close.hpp"

namespace {

using tandem::app::close_bounded;
using namespace std::chrono_literals;

TEST(BoundedClose, AClosingTeardownIsWaitedForAndSaysNothing) {
  bool closed = false;
  std::string said;
  close_bounded("the test participant", 2000ms, 7, [&](const std::string& w) { said = w; }, [&] {
    std::this_thread::sleep_for(50ms);
    closed = true;
  });
  EXPECT_TRUE(closed);
  EXPECT_EQ(said, "");
}

TEST(BoundedClose, AHungTeardownEndsTheProcessWithTheRunsExitCode) {
  EXPECT_EXIT(close_bounded("the test participant", 200ms, 3, [](const std::string& w) { std::cerr << w << "\n"; },
                            [] { std::this_thread::sleep_for(60s); }),
              ::testing::ExitedWithCode(3), "warning: the test participant did not close within 200 ms");
}

}  // namespace
