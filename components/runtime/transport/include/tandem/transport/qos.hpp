// Vendor-neutral QoS: what a profile in qos/profiles.xml resolves to. Every backend maps this
// struct onto its own API and reads its created entities back into it (for tests). A policy a
// vendor cannot honour is an error at mapping time, never a silent default.
#pragma once
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace tandem::transport {

inline constexpr int64_t kInfiniteNs = std::numeric_limits<int64_t>::max();
inline constexpr int32_t kUnlimited = -1;  // resource limits

enum class Reliability { BestEffort, Reliable };
enum class HistoryKind { KeepLast, KeepAll };
enum class Durability { Volatile, TransientLocal };
enum class LivelinessKind { Automatic, ManualByTopic };
enum class DataRepresentation { Xcdr1 };

struct QosProfile {
  std::string name;  // e.g. "lockstep::Frame"; not compared by operator==
  Reliability reliability = Reliability::Reliable;
  int64_t max_blocking_time_ns = 100'000'000;
  HistoryKind history = HistoryKind::KeepLast;
  int32_t history_depth = 1;
  Durability durability = Durability::Volatile;
  // Transient-local depth served to late joiners. Cyclone 0.10 takes it from
  // durability_service.history, not from history (dds-runtime.md B.1.4), so the mapping
  // mirrors history_depth into it; the loader sets it equal to history_depth.
  int32_t durability_service_depth = 1;
  int64_t deadline_ns = kInfiniteNs;
  int64_t lifespan_ns = kInfiniteNs;
  LivelinessKind liveliness = LivelinessKind::Automatic;
  int64_t liveliness_lease_ns = kInfiniteNs;
  int32_t max_samples = kUnlimited;
  int32_t max_instances = kUnlimited;
  int32_t max_samples_per_instance = kUnlimited;
  DataRepresentation representation = DataRepresentation::Xcdr1;
  // PARTITION of the entity's publisher or subscriber; empty = the default partition "".
  // Not in qos/profiles.xml: the topic table says which topics are partitioned, by key
  // (TopicInfo::partition_by_key), and the ports set it per writer and reader. A writer and a
  // reader match if some name of one equals a name of the other, or one is a wildcard pattern
  // ('*', '?') the other matches (two patterns never match: DDS 1.4 2.2.3.13, Cyclone's rule).
  std::vector<std::string> partitions;

  bool same_policies(const QosProfile& o) const {
    return reliability == o.reliability && max_blocking_time_ns == o.max_blocking_time_ns &&
           history == o.history && history_depth == o.history_depth && durability == o.durability &&
           durability_service_depth == o.durability_service_depth && deadline_ns == o.deadline_ns &&
           lifespan_ns == o.lifespan_ns && liveliness == o.liveliness &&
           liveliness_lease_ns == o.liveliness_lease_ns && max_samples == o.max_samples &&
           max_instances == o.max_instances && max_samples_per_instance == o.max_samples_per_instance &&
           representation == o.representation && partitions == o.partitions;
  }
};

/// A recorder's reader of a topic whose profile is `q`: it should keep every sample it receives,
/// even while it runs behind the writers. So a KEEP_LAST history holds at least `min_depth`
/// samples per instance (any number in all), and the lifespan is infinite: Fast DDS 2.9 applies
/// a reader's own lifespan on arrival, so a recorder 100 ms behind an async State stream (lifespan
/// 100 ms) would drop every sample. Neither history, resource limits nor lifespan is
/// request-offered, so the reader still matches every writer of the profile.
inline QosProfile recording_reader_qos(QosProfile q, int32_t min_depth) {
  q.lifespan_ns = kInfiniteNs;
  if (q.history == HistoryKind::KeepLast) {
    q.history_depth = std::max(q.history_depth, min_depth);
    q.durability_service_depth = q.history_depth;  // Fast DDS requires them equal
    q.max_samples = q.max_samples_per_instance = kUnlimited;
  }
  return q;
}

}  // namespace tandem::transport
