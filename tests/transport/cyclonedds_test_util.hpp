// Shared helpers of the Cyclone backend's tests: iteration over every topic type, samples at
// their IDL bounds, an independent XCDR1 serializer of the project structs (to check Cyclone's
// bytes against), bounded waits, and QoS profiles for the tests.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "backends.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/container_traits.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem::cyctest {

/// A Cyclone participant's options: named `name`, on this test process's domain, loopback.
inline transport::ParticipantOptions cyclone_options(const std::string& name) {
  transport::ParticipantOptions o;
  o.vendor = transport::Vendor::CycloneDds;
  o.domain_id = test::test_domain();
  o.name = name;
  return o;
}

/// That participant, made by the backend itself (not through the factory).
inline std::unique_ptr<transport::Participant> cyclone_participant(const std::string& name) {
  return transport::make_cyclonedds_participant(cyclone_options(name));
}

template <class T>
struct Tag {
  using type = T;
};

/// f(Tag<T>{}) for every topic type, in IDL order.
template <class F>
void for_each_topic_type(F&& f) {
  std::apply([&](auto... t) { (f(Tag<decltype(t)>{}), ...); }, msg::TopicTypes{});
}

using transport::is_array;
using transport::is_vector;

/// Fills `value` randomly with every bounded sequence and string exactly at its bound, and
/// unbounded ones at `unbounded_len` (the largest samples the IDL allows).
template <class T>
void fill_at_bound(T& value, std::mt19937_64& rng, std::size_t unbounded_len, std::size_t bound = 0) {
  if constexpr (std::is_same_v<T, std::string>) {
    value.resize(bound ? bound : unbounded_len);
    for (char& c : value) c = static_cast<char>('A' + rng() % 26);
  } else if constexpr (transport::is_message<T>::value) {
    T::visit(value, [&](const auto& info, auto& field) { fill_at_bound(field, rng, unbounded_len, info.bound); });
  } else if constexpr (is_vector<T>::value) {
    value.resize(bound ? bound : unbounded_len);
    for (auto& e : value) fill_at_bound(e, rng, unbounded_len, 0);
  } else if constexpr (is_array<T>::value) {
    for (auto& e : value) fill_at_bound(e, rng, unbounded_len, bound);
  } else {
    transport::fill_random(value, rng);
  }
}

/// An XCDR1 (classic CDR, little endian) serializer of the project structs, written from the
/// IDL rules (OMG DDS-XTypes 1.3 7.4.1: primitives aligned to their size, strings as uint32
/// length incl. NUL + bytes + NUL, sequences as uint32 count + elements, enums as int32,
/// @final structs as their members in order). Independent of the backend's converters: a test
/// compares Cyclone's serialized payload with it.
class Xcdr1 {
 public:
  const std::vector<uint8_t>& bytes() const { return out_; }

  template <class T>
  void put(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      out_.push_back(v ? 1 : 0);
    } else if constexpr (std::is_enum_v<T>) {
      put(static_cast<int32_t>(v));
    } else if constexpr (std::is_arithmetic_v<T>) {
      align(sizeof(T));
      const std::size_t at = out_.size();
      out_.resize(at + sizeof(T));
      std::memcpy(out_.data() + at, &v, sizeof(T));  // little-endian host
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<uint32_t>(v.size() + 1));
      out_.insert(out_.end(), v.begin(), v.end());
      out_.push_back(0);
    } else if constexpr (transport::is_message<T>::value) {
      T::visit(v, [&](const auto&, const auto& field) { put(field); });
    } else if constexpr (is_vector<T>::value) {
      put(static_cast<uint32_t>(v.size()));
      for (const auto& e : v) put(e);
    } else {
      for (const auto& e : v) put(e);  // std::array
    }
  }

 private:
  void align(std::size_t a) {
    while (out_.size() % a) out_.push_back(0);
  }
  std::vector<uint8_t> out_;
};

/// Waits on the participant's Notifier until pred() holds or the timeout passes.
inline bool wait_until(transport::Notifier& n, std::chrono::milliseconds timeout, const std::function<bool()>& pred) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  uint64_t seen = n.generation();
  while (!pred()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return pred();
    // Short slices: some conditions (e.g. matching seen from the other participant) signal
    // another participant's Notifier.
    seen = n.wait_for(seen, std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(20)));
  }
  return true;
}

/// Reliable, keep-all, transient-local: every sample written reaches a reader that matches
/// while the writer exists.
inline transport::QosProfile reliable_keep_all(const std::string& name = "test::ReliableKeepAll") {
  transport::QosProfile q;
  q.name = name;
  q.reliability = transport::Reliability::Reliable;
  q.max_blocking_time_ns = 1'000'000'000;
  q.history = transport::HistoryKind::KeepAll;
  q.history_depth = 1;
  q.durability = transport::Durability::TransientLocal;
  q.durability_service_depth = 1000;
  return q;
}

}  // namespace tandem::cyctest
