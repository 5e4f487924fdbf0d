// bench_thread_handoff: what one meeting of two threads costs, the price per step of stepping
// the helicopters and the cable of one process on two threads (docs/performance.md).
//
//   bench_thread_handoff [HANDOFFS]
//
// Two threads of this process pass a token back and forth HANDOFFS times (default 20000),
// once through a mutex and condition variable and once by spinning on an atomic. Prints one
// JSON line per method: {"method", "handoffs", "round_trip_us"}.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double condvar_round_trip_us(int n) {
  std::mutex m;
  std::condition_variable cv;
  int turn = 0;  // 1: the other thread's turn
  const auto t0 = std::chrono::steady_clock::now();
  std::thread other([&] {
    for (int i = 0; i < n; ++i) {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return turn == 1; });
      turn = 0;
      cv.notify_one();
    }
  });
  for (int i = 0; i < n; ++i) {
    std::unique_lock lock(m);
    turn = 1;
    cv.notify_one();
    cv.wait(lock, [&] { return turn == 0; });
  }
  other.join();
  return seconds_since(t0) * 1e6 / n;
}

double spin_round_trip_us(int n) {
  std::atomic<int> turn{0};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread other([&] {
    for (int i = 0; i < n; ++i) {
      while (turn.load(std::memory_order_acquire) != 1) {
      }
      turn.store(0, std::memory_order_release);
    }
  });
  for (int i = 0; i < n; ++i) {
    turn.store(1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 0) {
    }
  }
  other.join();
  return seconds_since(t0) * 1e6 / n;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  if (n < 1) {
    std::fprintf(stderr, "usage: bench_thread_handoff [HANDOFFS >= 1]\n");
    return 2;
  }
  std::printf("{\"method\": \"condition_variable\", \"handoffs\": %d, \"round_trip_us\": %.2f}\n", n,
              condvar_round_trip_us(n));
  std::printf("{\"method\": \"spin\", \"handoffs\": %d, \"round_trip_us\": %.2f}\n", n, spin_round_trip_us(n));
  return 0;
}
