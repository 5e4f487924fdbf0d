#include "bounded_close.hpp"

#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

namespace tandem::app {

void close_bounded(const std::string& what, std::chrono::milliseconds bound, int exit_code,
                   const std::function<void(const std::string&)>& say, const std::function<void()>& close) {
  std::mutex m;
  std::condition_variable cv;
  bool closed = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(m);
    if (cv.wait_for(lock, bound, [&] { return closed; })) return;
    say("warning: " + what + " did not close within " + std::to_string(bound.count()) +
        " ms (a deadlock in the vendor's teardown); leaving without it: the run's results are written");
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(exit_code);
  });
  close();
  {
    std::lock_guard<std::mutex> lock(m);
    closed = true;
  }
  cv.notify_one();
  watchdog.join();
}

}  // namespace tandem::app
