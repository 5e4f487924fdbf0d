// Integer schedules on the 1 ms physics step counter.
//
// A stream with rate R Hz has frames at steps s_j = floor(j * 1000 / R) + offset, j = 0, 1, ...
// (dds-runtime.md B.1.2: 60 Hz falls on steps 0, 16, 33, 50, ... on every run, deployment and
// vendor). R = 1000 is every step; R = 0 is a single frame at `offset`.
#pragma once
#include <cstdint>
#include <optional>

namespace tandem::runtime {

using Step = uint64_t;
inline constexpr int64_t kStepNs = 1'000'000;   // [ns] one physics step
inline constexpr uint32_t kStepsPerSecond = 1000;

struct Schedule {
  uint32_t rate_hz = kStepsPerSecond;
  Step offset = 0;

  static Schedule every_step() { return Schedule{kStepsPerSecond, 0}; }
  static Schedule once_at(Step s) { return Schedule{0, s}; }
  static Schedule at_rate(uint32_t hz, Step offset = 0) { return Schedule{hz, offset}; }

  /// Step of frame j.
  Step step_of(uint64_t j) const {
    if (rate_hz == kStepsPerSecond) return j + offset;  // every step: the formula below, without dividing
    return rate_hz == 0 ? offset : (j * kStepsPerSecond) / rate_hz + offset;
  }
  /// The index j of the last frame at or before step k; nullopt when none is.
  std::optional<uint64_t> last_index_at_or_before(int64_t k) const {
    const int64_t rel = k - static_cast<int64_t>(offset);
    if (rel < 0) return std::nullopt;
    if (rate_hz == 0) return 0;
    if (rate_hz == kStepsPerSecond) return static_cast<uint64_t>(rel);  // ((rel + 1) 1000 - 1) / 1000
    // floor(j*1000/R) <= rel  <=>  j*1000 < (rel+1)*R  <=>  j <= ((rel+1)*R - 1) / 1000
    return (static_cast<uint64_t>(rel + 1) * rate_hz - 1) / kStepsPerSecond;
  }
  /// The greatest scheduled step s <= k; nullopt when none is.
  std::optional<Step> latest_at_or_before(int64_t k) const {
    auto j = last_index_at_or_before(k);
    if (!j) return std::nullopt;
    return step_of(*j);
  }
  bool contains(Step s) const {
    auto latest = latest_at_or_before(static_cast<int64_t>(s));
    return latest && *latest == s;
  }
};

}  // namespace tandem::runtime
