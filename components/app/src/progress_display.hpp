// Progress of a long run: simulated time, percentage and real-time factor, redrawn in place
// on a terminal and printed as plain lines (every 10 s of wall time) otherwise.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace tandem::app {

class ProgressDisplay {
 public:
  ProgressDisplay(std::string label, bool enabled)
      : label_(std::move(label)), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

  void update(uint64_t done_steps, uint64_t total_steps, double wall_s) {
    if (!enabled_ || total_steps == 0) return;
    const double sim_s = static_cast<double>(done_steps) * 1e-3;
    const double pct = 100.0 * static_cast<double>(done_steps) / static_cast<double>(total_steps);
    const double rtf = wall_s > 0 ? sim_s / wall_s : 0.0;
    if (tty_) {
      std::fprintf(stderr, "\r%s: t = %8.2f s / %.2f s  %5.1f %%  real-time factor %6.2f ", label_.c_str(), sim_s,
                   static_cast<double>(total_steps) * 1e-3, pct, rtf);
      drawn_ = true;
    } else if (wall_s - last_line_s_ >= 10.0 || done_steps == total_steps) {
      last_line_s_ = wall_s;
      std::fprintf(stderr, "%s: t = %.2f s / %.2f s (%.1f %%), real-time factor %.2f\n", label_.c_str(), sim_s,
                   static_cast<double>(total_steps) * 1e-3, pct, rtf);
    }
    std::fflush(stderr);
  }

  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  bool enabled_;
  bool tty_;
  bool drawn_ = false;
  double last_line_s_ = -1e9;
};

}  // namespace tandem::app
