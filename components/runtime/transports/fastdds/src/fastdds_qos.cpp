// QosProfile <-> Fast DDS 2.9 DataWriterQos / DataReaderQos (dds-runtime.md B.3.3).
#include "fastdds_qos.hpp"

#include <algorithm>
#include <limits>

#include "tandem/transport/transport.hpp"
#include "tandem_fastdds_knobs.hpp"

namespace tandem::transport::fastdds_detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using fastdds_gen::kFastKnobs;

namespace {

constexpr int64_t kNsPerS = 1'000'000'000;

[[noreturn]] void fail(const QosProfile& p, const QosContext& ctx, const std::string& policy, const std::string& what) {
  throw TransportError("fastdds: QoS profile '" + p.name + "' on topic '" + ctx.topic + "': policy " + policy + ": " +
                       what);
}

bool limited(int32_t v) { return v != kUnlimited; }

// Fast DDS treats <= 0 as "unlimited"; 0 is the value both its older (== 0) and newer (<= 0)
// history code paths read as unlimited.
int32_t to_fast_limit(int32_t v) { return v == kUnlimited ? 0 : v; }
int32_t from_fast_limit(int32_t v) { return v <= 0 ? kUnlimited : v; }

dds::HistoryQosPolicyKind to_fast(HistoryKind k) {
  return k == HistoryKind::KeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
}

void set_common(const QosProfile& p, const QosContext& ctx, dds::ReliabilityQosPolicy& reliability,
                dds::DurabilityQosPolicy& durability, dds::DurabilityServiceQosPolicy& durability_service,
                dds::DeadlineQosPolicy& deadline, dds::LifespanQosPolicy& lifespan,
                dds::LivelinessQosPolicy& liveliness, dds::HistoryQosPolicy& history,
                dds::ResourceLimitsQosPolicy& limits, dds::DataRepresentationQosPolicy& representation,
                dds::DataSharingQosPolicy& data_sharing, eprosima::fastrtps::rtps::MemoryManagementPolicy_t& memory) {
  reliability.kind = p.reliability == Reliability::Reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  reliability.max_blocking_time = to_duration(p.max_blocking_time_ns, "reliability.max_blocking_time");

  durability.kind = p.durability == Durability::TransientLocal ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                               : dds::VOLATILE_DURABILITY_QOS;
  // Fast DDS serves transient-local late joiners from `history` (validate_profile requires the
  // two depths to agree); durability_service is stored as the mirror Cyclone needs, so that the
  // readback shows the same profile on both vendors.
  durability_service.history_kind = to_fast(p.history);
  durability_service.history_depth = p.durability_service_depth;
  // Fast DDS announces this policy in its SEDP data when it differs from the default, so it
  // must be valid DDS: unlimited is LENGTH_UNLIMITED (-1). With Fast's 0 ("unlimited" in
  // resource_limits) Cyclone rejects the whole endpoint ("pid 1e (DURABILITY_SERVICE) invalid")
  // and never matches it (seen in fastdds_cyclone_discovery_test).
  durability_service.max_samples = p.max_samples;
  durability_service.max_instances = p.max_instances;
  durability_service.max_samples_per_instance = p.max_samples_per_instance;
  durability_service.service_cleanup_delay = Duration_t(0, 0);

  deadline.period = to_duration(p.deadline_ns, "deadline.period");
  lifespan.duration = to_duration(p.lifespan_ns, "lifespan.duration");

  liveliness.kind = p.liveliness == LivelinessKind::Automatic ? dds::AUTOMATIC_LIVELINESS_QOS
                                                              : dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  liveliness.lease_duration = to_duration(p.liveliness_lease_ns, "liveliness.lease_duration");
  // Fast-only field, default infinite: without it an AUTOMATIC writer never asserts itself
  // within the lease (dds-runtime.md B.2.1). lease/3 leaves two announcements of slack.
  liveliness.announcement_period = p.liveliness_lease_ns == kInfiniteNs
                                       ? eprosima::fastrtps::c_TimeInfinite
                                       : to_duration(p.liveliness_lease_ns / 3, "liveliness.announcement_period");

  history.kind = to_fast(p.history);
  history.depth = p.history_depth;

  // All three limits explicitly, always (Fast's defaults 5000/10/400 would cap keyed topics at
  // 10 instances). allocated_samples is what is reserved up front; it may not exceed max_samples.
  limits.max_samples = to_fast_limit(p.max_samples);
  limits.max_instances = to_fast_limit(p.max_instances);
  limits.max_samples_per_instance = to_fast_limit(p.max_samples_per_instance);
  limits.allocated_samples = limited(p.max_samples) ? std::min(p.max_samples, 100) : 100;
  limits.extra_samples = 1;

  representation.m_value.clear();
  representation.m_value.push_back(dds::XCDR_DATA_REPRESENTATION);  // XCDR1, with @final types

  if (kFastKnobs.data_sharing == fastdds_gen::DataSharing::Off) {
    data_sharing.off();
  } else {
    data_sharing.automatic();
  }
  memory = ctx.max_serialized_bytes > kFastKnobs.dynamic_memory_above_bytes
               ? eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE
               : eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

Reliability from_fast(dds::ReliabilityQosPolicyKind k) {
  return k == dds::RELIABLE_RELIABILITY_QOS ? Reliability::Reliable : Reliability::BestEffort;
}

void read_common(QosProfile& p, const dds::ReliabilityQosPolicy& reliability, const dds::DurabilityQosPolicy& durability,
                 const dds::DurabilityServiceQosPolicy& durability_service, const dds::DeadlineQosPolicy& deadline,
                 const dds::LifespanQosPolicy& lifespan, const dds::LivelinessQosPolicy& liveliness,
                 const dds::HistoryQosPolicy& history, const dds::ResourceLimitsQosPolicy& limits,
                 const dds::DataRepresentationQosPolicy& representation) {
  p.reliability = from_fast(reliability.kind);
  p.max_blocking_time_ns = from_duration(reliability.max_blocking_time);
  switch (durability.kind) {
    case dds::VOLATILE_DURABILITY_QOS: p.durability = Durability::Volatile; break;
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS: p.durability = Durability::TransientLocal; break;
    default:
      throw TransportError("fastdds: readback of '" + p.name +
                           "': policy durability: the entity holds TRANSIENT or PERSISTENT, which no profile can express");
  }
  p.durability_service_depth = durability_service.history_depth;
  p.deadline_ns = from_duration(deadline.period);
  p.lifespan_ns = from_duration(lifespan.duration);
  switch (liveliness.kind) {
    case dds::AUTOMATIC_LIVELINESS_QOS: p.liveliness = LivelinessKind::Automatic; break;
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS: p.liveliness = LivelinessKind::ManualByTopic; break;
    default:
      throw TransportError("fastdds: readback of '" + p.name +
                           "': policy liveliness: the entity holds MANUAL_BY_PARTICIPANT, which no profile can express");
  }
  p.liveliness_lease_ns = from_duration(liveliness.lease_duration);
  p.history = history.kind == dds::KEEP_LAST_HISTORY_QOS ? HistoryKind::KeepLast : HistoryKind::KeepAll;
  p.history_depth = history.depth;
  p.max_samples = from_fast_limit(limits.max_samples);
  p.max_instances = from_fast_limit(limits.max_instances);
  p.max_samples_per_instance = from_fast_limit(limits.max_samples_per_instance);
  // An empty list means XCDR1 on Fast DDS 2.9 (it never announces anything else, A.2.6).
  const auto& reps = representation.m_value;
  if (reps.empty() || (reps.size() == 1 && reps[0] == dds::XCDR_DATA_REPRESENTATION)) {
    p.representation = DataRepresentation::Xcdr1;
  } else {
    throw TransportError("fastdds: readback of '" + p.name +
                         "': policy data_representation: the entity holds a representation other than XCDR1");
  }
}

}  // namespace

Duration_t to_duration(int64_t ns, const std::string& what) {
  if (ns == kInfiniteNs) return eprosima::fastrtps::c_TimeInfinite;
  if (ns < 0) throw TransportError("fastdds: " + what + " of " + std::to_string(ns) + " ns is negative");
  const int64_t s = ns / kNsPerS;
  if (s >= Duration_t::INFINITE_SECONDS)
    throw TransportError("fastdds: " + what + " of " + std::to_string(ns) +
                         " ns does not fit Fast DDS's 31-bit seconds (use infinite)");
  return Duration_t(static_cast<int32_t>(s), static_cast<uint32_t>(ns % kNsPerS));
}

int64_t from_duration(const Duration_t& d) {
  if (d.is_infinite()) return kInfiniteNs;
  return static_cast<int64_t>(d.seconds) * kNsPerS + static_cast<int64_t>(d.nanosec);
}

void validate_profile(const QosProfile& p, const QosContext& ctx) {
  // history
  if (p.history == HistoryKind::KeepLast && p.history_depth < 1)
    fail(p, ctx, "history.depth", "KEEP_LAST needs a depth of at least 1, got " + std::to_string(p.history_depth));

  // resource_limits: positive or unlimited, and consistent the way Fast DDS checks them.
  const std::pair<const char*, int32_t> limits[] = {{"resource_limits.max_samples", p.max_samples},
                                                    {"resource_limits.max_instances", p.max_instances},
                                                    {"resource_limits.max_samples_per_instance", p.max_samples_per_instance}};
  for (const auto& [name, v] : limits)
    if (v != kUnlimited && v < 1) fail(p, ctx, name, "must be positive or unlimited (-1), got " + std::to_string(v));
  if (p.history == HistoryKind::KeepLast && limited(p.max_samples_per_instance) &&
      p.history_depth > p.max_samples_per_instance)
    fail(p, ctx, "history.depth",
         "depth " + std::to_string(p.history_depth) + " exceeds resource_limits.max_samples_per_instance " +
             std::to_string(p.max_samples_per_instance) + " (Fast DDS 2.9 would silently use the smaller value)");
  if (p.history == HistoryKind::KeepLast && limited(p.max_samples) && p.history_depth > p.max_samples)
    fail(p, ctx, "history.depth",
         "depth " + std::to_string(p.history_depth) + " exceeds resource_limits.max_samples " + std::to_string(p.max_samples));
  if (limited(p.max_samples) && limited(p.max_samples_per_instance)) {
    const int64_t instances = limited(p.max_instances) ? p.max_instances : 1;
    if (static_cast<int64_t>(p.max_samples) < instances * p.max_samples_per_instance)
      fail(p, ctx, "resource_limits",
           "max_samples " + std::to_string(p.max_samples) + " is below max_instances x max_samples_per_instance (" +
               std::to_string(instances) + " x " + std::to_string(p.max_samples_per_instance) +
               "); Fast DDS rejects this");
  }

  // durability / durability_service
  if (p.durability == Durability::TransientLocal) {
    if (p.durability_service_depth < 1)
      fail(p, ctx, "durability_service.history_depth",
           "transient-local needs a depth of at least 1, got " + std::to_string(p.durability_service_depth));
    if (p.history == HistoryKind::KeepLast && p.durability_service_depth != p.history_depth)
      fail(p, ctx, "durability_service.history_depth",
           "depth " + std::to_string(p.durability_service_depth) + " differs from history depth " +
               std::to_string(p.history_depth) +
               ": Fast DDS 2.9 serves transient-local late joiners from the writer history, so it cannot honour a "
               "different durability-service depth");
  }

  // durations
  auto check_duration = [&](const char* name, int64_t ns, bool allow_zero) {
    if (ns == kInfiniteNs) return;
    if (ns < 0 || (!allow_zero && ns == 0))
      fail(p, ctx, name, std::string("must be ") + (allow_zero ? "non-negative" : "positive") + " or infinite, got " +
                             std::to_string(ns) + " ns");
    if (ns / kNsPerS >= Duration_t::INFINITE_SECONDS)
      fail(p, ctx, name, std::to_string(ns) + " ns does not fit Fast DDS's 31-bit seconds (use infinite)");
  };
  check_duration("reliability.max_blocking_time", p.max_blocking_time_ns, true);
  check_duration("deadline.period", p.deadline_ns, false);
  check_duration("lifespan.duration", p.lifespan_ns, false);
  check_duration("liveliness.lease_duration", p.liveliness_lease_ns, false);
  if (p.liveliness_lease_ns != kInfiniteNs && p.liveliness_lease_ns < 3)
    fail(p, ctx, "liveliness.lease_duration", "too short to derive an announcement period (lease/3)");

  // data_representation: the neutral enum has XCDR1 only, which Fast DDS 2.9 supports.
  if (p.representation != DataRepresentation::Xcdr1)
    fail(p, ctx, "data_representation", "Fast DDS 2.9 only puts XCDR1 on the wire");
}

dds::DataWriterQos to_writer_qos(const QosProfile& p, const QosContext& ctx) {
  validate_profile(p, ctx);
  dds::DataWriterQos q;  // compiled-in defaults only; no XML profile is ever loaded
  set_common(p, ctx, q.reliability(), q.durability(), q.durability_service(), q.deadline(), q.lifespan(), q.liveliness(),
             q.history(), q.resource_limits(), q.representation(), q.data_sharing(), q.endpoint().history_memory_policy);
  // Policies the neutral profile does not name, pinned to the DDS defaults Fast DDS implements.
  q.ownership().kind = dds::SHARED_OWNERSHIP_QOS;
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.latency_budget().duration = Duration_t(0, 0);
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
  // Vendor knobs (qos/vendor/fastdds.json).
  q.publish_mode().kind = kFastKnobs.publish_mode == fastdds_gen::PublishMode::Synchronous
                              ? dds::SYNCHRONOUS_PUBLISH_MODE
                              : dds::ASYNCHRONOUS_PUBLISH_MODE;
  q.reliable_writer_qos().times.heartbeatPeriod =
      to_duration(kFastKnobs.reliable_writer_heartbeat_period_ns, "knob reliable_writer_heartbeat_period_ns");
  q.reliable_writer_qos().disable_heartbeat_piggyback = !kFastKnobs.reliable_writer_heartbeat_piggyback;
  return q;
}

dds::DataReaderQos to_reader_qos(const QosProfile& p, const QosContext& ctx) {
  validate_profile(p, ctx);
  dds::DataReaderQos q;
  set_common(p, ctx, q.reliability(), q.durability(), q.durability_service(), q.deadline(), q.lifespan(), q.liveliness(),
             q.history(), q.resource_limits(), q.type_consistency().representation, q.data_sharing(),
             q.endpoint().history_memory_policy);
  q.ownership().kind = dds::SHARED_OWNERSHIP_QOS;
  q.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  q.latency_budget().duration = Duration_t(0, 0);
  q.time_based_filter().minimum_separation = Duration_t(0, 0);
  return q;
}

QosProfile from_writer_qos(const dds::DataWriterQos& q, const std::string& profile_name) {
  QosProfile p;
  p.name = profile_name;
  read_common(p, q.reliability(), q.durability(), q.durability_service(), q.deadline(), q.lifespan(), q.liveliness(),
              q.history(), q.resource_limits(), q.representation());
  return p;
}

QosProfile from_reader_qos(const dds::DataReaderQos& q, const std::string& profile_name) {
  QosProfile p;
  p.name = profile_name;
  read_common(p, q.reliability(), q.durability(), q.durability_service(), q.deadline(), q.lifespan(), q.liveliness(),
              q.history(), q.resource_limits(), q.type_consistency().representation);
  return p;
}

}  // namespace tandem::transport::fastdds_detail
