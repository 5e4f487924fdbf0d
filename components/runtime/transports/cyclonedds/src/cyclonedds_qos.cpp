#include "cyclonedds_qos.hpp"

#include <string>

#include "tandem/transport/transport.hpp"

namespace tandem::transport::cyclonedds {

namespace {

[[noreturn]] void fail(const QosProfile& p, const char* policy, const std::string& what) {
  throw TransportError("cyclonedds: QoS profile '" + p.name + "', policy '" + policy + "': " + what);
}

bool limited(int32_t v) { return v != kUnlimited; }

void check_limit(const QosProfile& p, const char* field, int32_t v) {
  if (v != kUnlimited && v < 1)
    fail(p, "resource_limits", std::string(field) + " = " + std::to_string(v) + " (must be >= 1 or unlimited)");
}

void check_duration(const QosProfile& p, const char* policy, int64_t ns, bool allow_zero) {
  if (ns < 0 || (!allow_zero && ns == 0))
    fail(p, policy, "duration " + std::to_string(ns) + " ns is not " + (allow_zero ? ">= 0" : "> 0"));
}

}  // namespace

void validate_for_cyclone(const QosProfile& p) {
  // Enumerators: a value outside the neutral enum cannot be mapped (e.g. a future kind).
  if (p.reliability != Reliability::BestEffort && p.reliability != Reliability::Reliable)
    fail(p, "reliability", "unknown kind " + std::to_string(static_cast<int>(p.reliability)));
  if (p.history != HistoryKind::KeepLast && p.history != HistoryKind::KeepAll)
    fail(p, "history", "unknown kind " + std::to_string(static_cast<int>(p.history)));
  if (p.durability != Durability::Volatile && p.durability != Durability::TransientLocal)
    fail(p, "durability", "unknown kind " + std::to_string(static_cast<int>(p.durability)) +
                              " (Cyclone 0.10 has no durability service for TRANSIENT/PERSISTENT)");
  if (p.liveliness != LivelinessKind::Automatic && p.liveliness != LivelinessKind::ManualByTopic)
    fail(p, "liveliness", "unknown kind " + std::to_string(static_cast<int>(p.liveliness)));
  if (p.representation != DataRepresentation::Xcdr1)
    fail(p, "data_representation",
         "representation " + std::to_string(static_cast<int>(p.representation)) +
             " is not XCDR1 (the only one both vendors share for @final types)");

  check_duration(p, "reliability", p.max_blocking_time_ns, true);
  check_duration(p, "deadline", p.deadline_ns, false);
  check_duration(p, "lifespan", p.lifespan_ns, false);
  check_duration(p, "liveliness", p.liveliness_lease_ns, false);

  if (p.history == HistoryKind::KeepLast && p.history_depth < 1)
    fail(p, "history", "KEEP_LAST depth " + std::to_string(p.history_depth) + " (must be >= 1)");

  check_limit(p, "max_samples", p.max_samples);
  check_limit(p, "max_instances", p.max_instances);
  check_limit(p, "max_samples_per_instance", p.max_samples_per_instance);
  // Cyclone's own consistency rules (ddsi_xqos_valid), checked here so the error says which.
  if (limited(p.max_samples) && limited(p.max_samples_per_instance) && p.max_samples_per_instance > p.max_samples)
    fail(p, "resource_limits", "max_samples_per_instance " + std::to_string(p.max_samples_per_instance) +
                                   " exceeds max_samples " + std::to_string(p.max_samples));
  if (p.history == HistoryKind::KeepLast && limited(p.max_samples_per_instance) &&
      p.history_depth > p.max_samples_per_instance)
    fail(p, "history", "KEEP_LAST depth " + std::to_string(p.history_depth) +
                           " exceeds resource_limits.max_samples_per_instance " +
                           std::to_string(p.max_samples_per_instance));

  // The transient-local depth (durability_service.history, KEEP_LAST) is always set, mirrored.
  if (p.durability_service_depth < 1)
    fail(p, "durability_service", "history depth " + std::to_string(p.durability_service_depth) + " (must be >= 1)");
  if (limited(p.max_samples_per_instance) && p.durability_service_depth > p.max_samples_per_instance)
    fail(p, "durability_service", "history depth " + std::to_string(p.durability_service_depth) +
                                      " exceeds resource_limits.max_samples_per_instance " +
                                      std::to_string(p.max_samples_per_instance));
}

QosPtr make_dds_qos(const QosProfile& p, EntityRole role) {
  validate_for_cyclone(p);
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(), p.reliability == Reliability::Reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       p.max_blocking_time_ns);
  dds_qset_history(q.get(), p.history == HistoryKind::KeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
                   p.history_depth);
  dds_qset_durability(q.get(),
                      p.durability == Durability::TransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q.get(), p.deadline_ns);
  dds_qset_liveliness(q.get(),
                      p.liveliness == LivelinessKind::Automatic ? DDS_LIVELINESS_AUTOMATIC : DDS_LIVELINESS_MANUAL_BY_TOPIC,
                      p.liveliness_lease_ns);
  dds_qset_resource_limits(q.get(), p.max_samples, p.max_instances, p.max_samples_per_instance);
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q.get(), 1, xcdr1);
  dds_qset_latency_budget(q.get(), 0);
  if (role == EntityRole::Writer) {
    // Writer-side policies (a Cyclone reader drops them, see the header).
    dds_qset_lifespan(q.get(), p.lifespan_ns);
    // B.1.4: Cyclone 0.10 takes the transient-local depth from here. Resource limits as the
    // writer's, so that Cyclone's consistency check holds.
    dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, p.durability_service_depth, p.max_samples,
                                p.max_instances, p.max_samples_per_instance);
  }
  return q;
}

QosProfile read_dds_qos(const dds_qos_t* q, EntityRole role, const std::string& name) {
  QosProfile r;
  r.name = name;
  auto missing = [&](const char* policy) -> void {
    throw TransportError("cyclonedds: QoS readback of '" + name + "': the entity has no " + policy + " policy");
  };

  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  if (!dds_qget_reliability(q, &rel, &blocking)) missing("reliability");
  r.reliability = rel == DDS_RELIABILITY_RELIABLE ? Reliability::Reliable : Reliability::BestEffort;
  r.max_blocking_time_ns = blocking;

  dds_history_kind_t hk;
  int32_t depth;
  if (!dds_qget_history(q, &hk, &depth)) missing("history");
  r.history = hk == DDS_HISTORY_KEEP_LAST ? HistoryKind::KeepLast : HistoryKind::KeepAll;
  r.history_depth = depth;

  dds_durability_kind_t dk;
  if (!dds_qget_durability(q, &dk)) missing("durability");
  if (dk == DDS_DURABILITY_VOLATILE)
    r.durability = Durability::Volatile;
  else if (dk == DDS_DURABILITY_TRANSIENT_LOCAL)
    r.durability = Durability::TransientLocal;
  else
    throw TransportError("cyclonedds: QoS readback of '" + name + "': durability kind " + std::to_string(dk) +
                         " has no QosProfile equivalent");

  dds_duration_t d;
  if (!dds_qget_deadline(q, &d)) missing("deadline");
  r.deadline_ns = d;

  dds_liveliness_kind_t lk;
  if (!dds_qget_liveliness(q, &lk, &d)) missing("liveliness");
  if (lk == DDS_LIVELINESS_AUTOMATIC)
    r.liveliness = LivelinessKind::Automatic;
  else if (lk == DDS_LIVELINESS_MANUAL_BY_TOPIC)
    r.liveliness = LivelinessKind::ManualByTopic;
  else
    throw TransportError("cyclonedds: QoS readback of '" + name + "': liveliness kind " + std::to_string(lk) +
                         " has no QosProfile equivalent");
  r.liveliness_lease_ns = d;

  if (!dds_qget_resource_limits(q, &r.max_samples, &r.max_instances, &r.max_samples_per_instance))
    missing("resource_limits");

  uint32_t n = 0;
  dds_data_representation_id_t* reps = nullptr;
  if (!dds_qget_data_representation(q, &n, &reps)) missing("data_representation");
  const bool xcdr1_only = n == 1 && reps && reps[0] == DDS_DATA_REPRESENTATION_XCDR1;
  std::string got;
  for (uint32_t i = 0; i < n; ++i) {
    if (i) got += ",";
    got += std::to_string(reps[i]);
  }
  dds_free(reps);
  if (!xcdr1_only)
    throw TransportError("cyclonedds: QoS readback of '" + name + "': data representation [" + got +
                         "] is not exactly [XCDR1]");
  r.representation = DataRepresentation::Xcdr1;

  if (role == EntityRole::Writer) {
    if (!dds_qget_lifespan(q, &d)) missing("lifespan");
    r.lifespan_ns = d;
    dds_duration_t cleanup;
    dds_history_kind_t ds_kind;
    int32_t ds_depth, ds_ms, ds_mi, ds_mspi;
    if (!dds_qget_durability_service(q, &cleanup, &ds_kind, &ds_depth, &ds_ms, &ds_mi, &ds_mspi))
      missing("durability_service");
    if (ds_kind != DDS_HISTORY_KEEP_LAST)
      throw TransportError("cyclonedds: QoS readback of '" + name + "': durability_service history is KEEP_ALL");
    r.durability_service_depth = ds_depth;
  } else {
    // Not reader policies in Cyclone: report the DDS defaults (see the header).
    r.lifespan_ns = kInfiniteNs;
    r.durability_service_depth = 1;
  }
  return r;
}

QosProfile readback_qos(dds_entity_t entity, EntityRole role, const std::string& name) {
  QosPtr q(dds_create_qos());
  const dds_return_t rc = dds_get_qos(entity, q.get());
  if (rc != DDS_RETCODE_OK)
    throw TransportError("cyclonedds: dds_get_qos for '" + name + "' failed: " + dds_strretcode(rc));
  return read_dds_qos(q.get(), role, name);
}

std::vector<std::string> readback_partitions(dds_entity_t group) {
  QosPtr q(dds_create_qos());
  const dds_return_t rc = dds_get_qos(group, q.get());
  if (rc != DDS_RETCODE_OK) throw TransportError(std::string("cyclonedds: dds_get_qos of a publisher/subscriber failed: ") + dds_strretcode(rc));
  uint32_t n = 0;
  char** names = nullptr;
  std::vector<std::string> out;
  if (!dds_qget_partition(q.get(), &n, &names)) return out;  // not set: the default partition
  for (uint32_t i = 0; i < n; ++i) {
    out.emplace_back(names[i]);
    dds_free(names[i]);
  }
  dds_free(names);
  return out;
}

}  // namespace tandem::transport::cyclonedds
