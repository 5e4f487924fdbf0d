#include "tandem/view/client_queue.hpp"

#include <cmath>

namespace tandem::view {

void ClientQueue::push(Frame f) {
  if (!f.droppable) {
    control_.push_back(std::move(f));
    return;
  }
  if (f.bytes.size() > max_bytes_) {  // never fits: it is the one dropped
    ++dropped_total_;
    return;
  }
  while (!data_.empty() && data_bytes_ + f.bytes.size() > max_bytes_) {
    data_bytes_ -= data_.front().bytes.size();
    data_.pop_front();
    ++dropped_total_;
  }
  data_bytes_ += f.bytes.size();
  data_.push_back(std::move(f));
}

std::optional<Frame> ClientQueue::pop() {
  if (!control_.empty()) {
    Frame f = std::move(control_.front());
    control_.pop_front();
    return f;
  }
  if (data_.empty()) return std::nullopt;
  Frame f = std::move(data_.front());
  data_.pop_front();
  data_bytes_ -= f.bytes.size();
  return f;
}

bool Decimator::keep(uint64_t stream, uint64_t t_ns) {
  if (rate_hz_ <= 0) return true;
  const auto bucket = static_cast<uint64_t>(std::floor(static_cast<long double>(t_ns) * rate_hz_ / 1e9L));
  auto it = last_.find(stream);
  if (it == last_.end()) {
    last_.emplace(stream, Last{bucket, t_ns});
    return true;
  }
  if (t_ns < it->second.t_ns || bucket > it->second.bucket) {
    it->second = Last{bucket, t_ns};
    return true;
  }
  return false;
}

}  // namespace tandem::view
