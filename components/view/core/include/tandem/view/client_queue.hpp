// What the server holds for one client: a byte-bounded queue of WebSocket frames in send order.
//
// Control frames (serverInfo, advertise, unadvertise, status) are never dropped. Data frames
// (messageData, time) are: when a push would take the data bytes over `max_bytes`, the oldest
// data frames go first, and a data frame larger than the whole bound is dropped itself. Each
// drop is counted; the server tells the client with a status message (take_new_drops). So a
// client that reads slowly, or not at all, costs at most `max_bytes` of memory and never holds
// up whoever pushes: push() never blocks and never waits for the network.
#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>

namespace tandem::view {

struct Frame {
  std::string bytes;
  bool binary = false;  // a binary WebSocket frame (messageData, time); text otherwise
  bool droppable = false;
};

class ClientQueue {
 public:
  explicit ClientQueue(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  void push(Frame f);
  /// The next frame to send: control frames before data frames (a status message about drops
  /// must not wait behind the data that overflowed); within each kind, in push order.
  std::optional<Frame> pop();
  bool empty() const { return control_.empty() && data_.empty(); }
  std::size_t data_bytes() const { return data_bytes_; }
  std::size_t max_bytes() const { return max_bytes_; }
  uint64_t dropped_total() const { return dropped_total_; }
  /// Drops since the last call (for the status message).
  uint64_t take_new_drops() {
    const uint64_t n = dropped_total_ - reported_;
    reported_ = dropped_total_;
    return n;
  }

 private:
  std::size_t max_bytes_;
  std::deque<Frame> control_, data_;
  std::size_t data_bytes_ = 0;
  uint64_t dropped_total_ = 0, reported_ = 0;
};

/// Keeps at most `max_rate_hz` messages per second of log time per stream (a channel and
/// instance key): a message is kept when it is the first of its 1/max_rate_hz time bucket
/// (bucket = floor(t * max_rate_hz)). Log time is the simulated time in lock-step runs, so what
/// a client receives does not depend on the wall clock. 0 keeps everything. A time that goes
/// back (a recording played again) starts the stream anew.
class Decimator {
 public:
  explicit Decimator(double max_rate_hz) : rate_hz_(max_rate_hz) {}
  bool keep(uint64_t stream, uint64_t t_ns);
  double max_rate_hz() const { return rate_hz_; }

 private:
  double rate_hz_;
  struct Last {
    uint64_t bucket;
    uint64_t t_ns;
  };
  std::unordered_map<uint64_t, Last> last_;
};

}  // namespace tandem::view
