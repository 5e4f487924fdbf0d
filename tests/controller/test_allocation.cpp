// tick() allocates nothing on the heap (fixed-size Eigen, pre-sized buffers), also with the
// 500-point wall. The global operator new of this test binary counts allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace tandem::test {
namespace {

TEST(Allocation, TickAllocatesNothing) {
  for (auto mode : {Combination::kNested, Combination::kStrictAugmented}) {
    ControllerParams p;
    p.combination = mode;
    FormationController ctrl(p);
    std::mt19937_64 rng(81);
    std::vector<ObstacleInput> wall;
    wall.reserve(500);
    for (int c = 0; c < 50; ++c) {
      ControllerInput in = eq4_input(random_q(rng), random_rate(rng), 0.2, 0.1);
      const Vector3 xi_c = (in.q.segment<3>(0) + in.q.segment<3>(4) + in.payload_p_world_m) / 3.0;
      wall.clear();
      for (int i = 0; i < 500; ++i)
        wall.push_back({xi_c + Vector3(2.0 + 0.01 * i, -5.0 + 0.02 * i, 0.5), Vector3::Zero(), i % 7 == 0 ? 0.01 : 0.0});
      in.obstacles = wall;
      TaskSet ts;
      const long before = g_allocations.load();
      const ControllerOutput out = ctrl.tick(in, &ts);
      const long after = g_allocations.load();
      EXPECT_EQ(after - before, 0) << "case " << c;
      EXPECT_TRUE(out.v_c.allFinite());
    }
  }
}

}  // namespace
}  // namespace tandem::test
