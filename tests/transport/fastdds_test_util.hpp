// Helpers shared by the Fast DDS backend tests: bounded waits, maximum-size samples, key
// pinning, and a baseline QoS profile. Generic over the generated message structs (visit), so
// no test lists a struct's fields by hand.
#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "tandem/msg/messages.hpp"
#include "tandem/transport/container_traits.hpp"
#include "tandem/transport/qos.hpp"
#include "tandem/transport/random_sample.hpp"

namespace tandem::test {

/// Polls `pred` until it holds or `timeout` passes; returns its last value. Every wait in the
/// Fast DDS tests is bounded by one of these.
inline bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout,
                       std::chrono::milliseconds poll = std::chrono::milliseconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(poll);
  }
}

using transport::is_array;
using transport::is_vector;

/// Fills every bounded sequence and string to exactly its IDL bound (unbounded ones to
/// `unbounded_len`), with random contents: the largest sample the IDL allows.
template <class T>
void fill_max(T& v, std::mt19937_64& rng, std::size_t bound = 0, std::size_t unbounded_len = 4096) {
  if constexpr (std::is_same_v<T, std::string>) {
    v.resize(bound ? bound : unbounded_len);
    for (char& c : v) c = static_cast<char>('a' + rng() % 26);
  } else if constexpr (is_vector<T>::value) {
    v.resize(bound ? bound : unbounded_len / 64);
    for (auto& e : v) fill_max(e, rng, 0, unbounded_len);
  } else if constexpr (is_array<T>::value) {
    for (auto& e : v) fill_max(e, rng, 0, unbounded_len);
  } else if constexpr (transport::is_message<T>::value) {
    T::visit(v, [&](const auto& info, auto& field) { fill_max(field, rng, info.bound, unbounded_len); });
  } else {
    transport::fill_random(v, rng);
  }
}

/// Sets every @key field of a topic sample to `value`, so all samples of a test share one
/// instance (and arrive in write order).
template <class T>
void set_keys(T& v, uint32_t value) {
  T::visit(v, [&](const auto& info, auto& field) {
    using F = std::decay_t<decltype(field)>;
    if constexpr (std::is_integral_v<F>) {
      if (info.key) field = static_cast<F>(value);
    }
  });
}

/// Reliable, transient-local, keep-last `depth`, everything else default: delivery without a
/// start-up race (late joiners get the history).
inline transport::QosProfile reliable_tl(int32_t depth, const std::string& name = "test::ReliableTL") {
  transport::QosProfile q;
  q.name = name;
  q.reliability = transport::Reliability::Reliable;
  q.durability = transport::Durability::TransientLocal;
  q.history = transport::HistoryKind::KeepLast;
  q.history_depth = depth;
  q.durability_service_depth = depth;
  return q;
}

}  // namespace tandem::test
