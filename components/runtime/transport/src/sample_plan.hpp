// Internal (library, wire probe, bus self-check): deterministic test samples for any topic type,
// and a checker that compares what arrived with what was sent, field by field.
//
// Sample i of a run is fill_random(seed, i) (tandem/transport/random_sample.hpp: every field random
// within its IDL bounds), with every integer @key field set to the instance number
// (i % instances) + 1, so a run exercises `instances` keyed instances. A receiver regenerates
// the same samples from the seed, so nothing but the seed crosses between processes.
#pragma once
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "tandem/transport/qos.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::transport::detail {

/// How many samples over how many instances a check publishes. The count is capped to what
/// the profile guarantees to deliver even if the reader takes nothing until the end: at most
/// the KEEP_LAST depth (or max_samples_per_instance) per instance, at most max_instances
/// instances, at most max_samples in all.
struct SamplePlan {
  std::size_t count = 0;
  std::size_t instances = 1;
};

inline SamplePlan plan_samples(bool keyed, const QosProfile& q, std::size_t wanted_count, std::size_t wanted_instances) {
  SamplePlan p;
  p.instances = keyed ? std::max<std::size_t>(1, wanted_instances) : 1;
  if (q.max_instances != kUnlimited) p.instances = std::min<std::size_t>(p.instances, q.max_instances);
  std::size_t per_instance = SIZE_MAX;
  if (q.history == HistoryKind::KeepLast) per_instance = static_cast<std::size_t>(q.history_depth);
  if (q.max_samples_per_instance != kUnlimited)
    per_instance = std::min<std::size_t>(per_instance, q.max_samples_per_instance);
  std::size_t cap = per_instance == SIZE_MAX ? SIZE_MAX : per_instance * p.instances;
  if (q.max_samples != kUnlimited) cap = std::min<std::size_t>(cap, q.max_samples);
  p.count = std::min(wanted_count, cap);
  p.instances = std::min(p.instances, std::max<std::size_t>(p.count, 1));
  return p;
}

template <class T>
T make_sample(uint64_t seed, std::size_t index, std::size_t instances) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), static_cast<uint32_t>(index),
                    static_cast<uint32_t>(static_cast<uint64_t>(index) >> 32)};
  std::mt19937_64 rng(seq);
  T s{};
  fill_random(s, rng);
  const auto instance = static_cast<uint32_t>(index % instances + 1);
  T::visit(s, [&](const auto& info, auto& field) {
    using F = std::decay_t<decltype(field)>;
    if constexpr (std::is_integral_v<F> && !std::is_same_v<F, bool>) {
      if (info.key) field = static_cast<F>(instance);
    }
  });
  return s;
}

/// The sample a writer repeats before its planned stream until the reader has one. A match on
/// both sides is not enough: a Cyclone volatile reader drops a Fast writer's samples until
/// Fast's first HEARTBEAT has reached it (dds-runtime.md A.2.5), even with both sides matched.
/// Once a sync sample is through, the reliable session is up. It comes from
/// another stream of the same seed, so it equals no planned sample, and it carries instance 1,
/// so it takes no instance of its own.
template <class T>
T make_sync_sample(uint64_t seed) {
  return make_sample<T>(seed ^ 0x53594e4353594e43ull, 0, 1);  // "SYNCSYNC"
}

/// Consumes received samples of one run and says whether exactly the planned samples
/// arrived, each bit-equal to the one sent, in order per instance. Sync samples are noted
/// (synced()) and are not part of the run.
template <class T>
class SampleChecker {
 public:
  SampleChecker(uint64_t seed, SamplePlan plan)
      : plan_(plan), key_(TypeOps::of<T>().key), sync_(make_sync_sample<T>(seed)) {
    for (std::size_t i = 0; i < plan.count; ++i) {
      T s = make_sample<T>(seed, i, plan.instances);
      auto& q = pending_[key_(&s)];
      q.push_back(Expected{i, std::move(s)});
    }
  }

  void consume(const T& got) {
    if (bit_equal(got, sync_)) {
      synced_ = true;
      return;
    }
    ++received_;
    const uint64_t k = key_(&got);
    auto it = pending_.find(k);
    if (it == pending_.end() || it->second.empty()) {
      note("sample " + std::to_string(received_) + " has an instance key that was not sent or is already complete");
      return;
    }
    const Expected& want = it->second.front();
    if (bit_equal(want.sample, got)) {
      ++valid_;
      it->second.pop_front();
      return;
    }
    for (const auto& e : it->second) {
      if (bit_equal(e.sample, got)) {
        note("sample " + std::to_string(e.index) + " arrived before sample " + std::to_string(want.index) +
             " of the same instance (lost or reordered)");
        return;
      }
    }
    note("a received sample equals no sent sample (expected sample " + std::to_string(want.index) +
         " next): some field differs");
  }

  std::size_t expected() const { return plan_.count; }
  std::size_t received() const { return received_; }
  std::size_t valid() const { return valid_; }
  bool complete() const { return valid_ == plan_.count; }
  bool exact() const { return complete() && received_ == plan_.count; }
  bool synced() const { return synced_; }
  const std::string& first_error() const { return first_error_; }

 private:
  struct Expected {
    std::size_t index;
    T sample;
  };
  void note(const std::string& e) {
    if (first_error_.empty()) first_error_ = e;
  }
  SamplePlan plan_;
  uint64_t (*key_)(const void*);
  T sync_;
  bool synced_ = false;
  std::map<uint64_t, std::deque<Expected>> pending_;
  std::size_t received_ = 0;
  std::size_t valid_ = 0;
  std::string first_error_;
};

}  // namespace tandem::transport::detail
