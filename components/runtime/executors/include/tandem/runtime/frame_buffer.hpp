// A lock-step input's buffered frames by step.
#pragma once
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tandem/runtime/component.hpp"

namespace tandem::runtime {

/// Frames by step, ascending. A sorted vector: frames arrive in step order, an input holds at
/// most the flow-control window, and its storage is reused, so filing and consuming frames
/// allocate nothing in the step loop.
class FrameBuffer {
 public:
  using Entry = std::pair<Step, ReceivedFrame>;
  /// False if a frame of that step is already buffered.
  bool emplace(Step step, const ReceivedFrame& f) {
    auto it = lower(step);
    if (it != v_.end() && it->first == step) return false;
    v_.emplace(it, step, f);
    return true;
  }
  bool contains(Step step) const { return find(step) != nullptr; }
  const ReceivedFrame& at(Step step) const {
    const ReceivedFrame* f = find(step);
    if (!f) throw std::out_of_range("FrameBuffer::at: no frame of step " + std::to_string(step));
    return *f;
  }
  /// Drops every frame before `step`.
  void erase_before(Step step) { v_.erase(v_.begin(), lower(step)); }
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  Step first_step() const { return v_.front().first; }
  Step last_step() const { return v_.back().first; }

 private:
  static bool before(const Entry& e, Step s) { return e.first < s; }
  std::vector<Entry>::iterator lower(Step step) { return std::lower_bound(v_.begin(), v_.end(), step, before); }
  const ReceivedFrame* find(Step step) const {
    auto it = std::lower_bound(v_.begin(), v_.end(), step, before);
    return it != v_.end() && it->first == step ? &it->second : nullptr;
  }
  std::vector<Entry> v_;
};

}  // namespace tandem::runtime
