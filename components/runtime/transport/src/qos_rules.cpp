#include "tandem/transport/qos_rules.hpp"

#include <fnmatch.h>

#include <sstream>

namespace tandem::transport {

namespace {
bool limited(int32_t v) { return v != kUnlimited; }

std::string duration_text(int64_t ns) { return ns == kInfiniteNs ? std::string("INFINITE") : std::to_string(ns) + "ns"; }

std::string limit_text(int32_t v) { return v == kUnlimited ? std::string("UNLIMITED") : std::to_string(v); }
}  // namespace

const char* to_string(Reliability v) { return v == Reliability::Reliable ? "RELIABLE" : "BEST_EFFORT"; }
const char* to_string(HistoryKind v) { return v == HistoryKind::KeepLast ? "KEEP_LAST" : "KEEP_ALL"; }
const char* to_string(Durability v) { return v == Durability::TransientLocal ? "TRANSIENT_LOCAL" : "VOLATILE"; }
const char* to_string(LivelinessKind v) { return v == LivelinessKind::Automatic ? "AUTOMATIC" : "MANUAL_BY_TOPIC"; }
const char* to_string(DataRepresentation) { return "XCDR1"; }

std::optional<std::string> qos_inconsistency(const QosProfile& q) {
  if (q.max_blocking_time_ns < 0) return "reliability.max_blocking_time: must not be negative";
  if (q.history == HistoryKind::KeepLast && q.history_depth < 1)
    return "history.depth: KEEP_LAST needs a depth >= 1, got " + std::to_string(q.history_depth);
  if (q.durability_service_depth < 1)
    return "durability_service.history_depth: must be >= 1, got " + std::to_string(q.durability_service_depth);
  if (q.deadline_ns <= 0) return "deadline.period: must be positive or infinite";
  if (q.lifespan_ns <= 0) return "lifespan.duration: must be positive or infinite";
  if (q.liveliness_lease_ns <= 0) return "liveliness.lease_duration: must be positive or infinite";
  for (auto [name, v] : {std::pair{"max_samples", q.max_samples}, std::pair{"max_instances", q.max_instances},
                         std::pair{"max_samples_per_instance", q.max_samples_per_instance}}) {
    if (v != kUnlimited && v < 1)
      return std::string("resource_limits.") + name + ": must be >= 1 or LENGTH_UNLIMITED, got " + std::to_string(v);
  }
  if (q.history == HistoryKind::KeepLast && limited(q.max_samples_per_instance) &&
      q.history_depth > q.max_samples_per_instance)
    return "history.depth: " + std::to_string(q.history_depth) + " exceeds resource_limits.max_samples_per_instance " +
           std::to_string(q.max_samples_per_instance);
  if (limited(q.max_samples) && limited(q.max_samples_per_instance) && q.max_samples < q.max_samples_per_instance)
    return "resource_limits.max_samples: " + std::to_string(q.max_samples) + " is below max_samples_per_instance " +
           std::to_string(q.max_samples_per_instance);
  return std::nullopt;
}

std::optional<std::string> rxo_mismatch(const QosProfile& w, const QosProfile& r) {
  // Each "offered >= requested" rule of DDS 1.4 table 2.2.3, in the order the spec lists them.
  if (static_cast<int>(w.reliability) < static_cast<int>(r.reliability))
    return std::string("reliability: writer offers ") + to_string(w.reliability) + ", reader requests " +
           to_string(r.reliability);
  if (static_cast<int>(w.durability) < static_cast<int>(r.durability))
    return std::string("durability: writer offers ") + to_string(w.durability) + ", reader requests " +
           to_string(r.durability);
  if (w.deadline_ns > r.deadline_ns)
    return "deadline: writer offers a period of " + duration_text(w.deadline_ns) + ", longer than the reader's " +
           duration_text(r.deadline_ns);
  if (static_cast<int>(w.liveliness) < static_cast<int>(r.liveliness))
    return std::string("liveliness: writer offers ") + to_string(w.liveliness) + ", reader requests " +
           to_string(r.liveliness);
  if (w.liveliness_lease_ns > r.liveliness_lease_ns)
    return "liveliness: writer offers a lease of " + duration_text(w.liveliness_lease_ns) +
           ", longer than the reader's " + duration_text(r.liveliness_lease_ns);
  if (w.representation != r.representation) return "data_representation: writer and reader differ";
  return std::nullopt;
}

bool same_reader_policies(const QosProfile& a, const QosProfile& b) {
  QosProfile x = a;
  x.lifespan_ns = b.lifespan_ns;
  x.durability_service_depth = b.durability_service_depth;
  return x.same_policies(b);
}

std::string describe(const QosProfile& q) {
  std::ostringstream o;
  o << "reliability=" << to_string(q.reliability) << "(max_blocking=" << duration_text(q.max_blocking_time_ns) << ")"
    << " history=" << to_string(q.history);
  if (q.history == HistoryKind::KeepLast) o << "(" << q.history_depth << ")";
  o << " durability=" << to_string(q.durability) << " durability_service_depth=" << q.durability_service_depth
    << " deadline=" << duration_text(q.deadline_ns) << " lifespan=" << duration_text(q.lifespan_ns)
    << " liveliness=" << to_string(q.liveliness) << "(lease=" << duration_text(q.liveliness_lease_ns) << ")"
    << " resource_limits=" << limit_text(q.max_samples) << "/" << limit_text(q.max_instances) << "/"
    << limit_text(q.max_samples_per_instance) << " representation=" << to_string(q.representation);
  if (!q.partitions.empty()) {
    o << " partitions=";
    for (std::size_t i = 0; i < q.partitions.size(); ++i) o << (i ? "," : "") << "'" << q.partitions[i] << "'";
  }
  return o.str();
}

namespace {
bool is_pattern(const std::string& s) { return s.find_first_of("*?") != std::string::npos; }
// One name against another: equal, or one a pattern the other (a plain name) matches.
bool partition_names_match(const std::string& a, const std::string& b) {
  if (!is_pattern(a) && !is_pattern(b)) return a == b;
  if (is_pattern(a) && is_pattern(b)) return false;
  const std::string& pattern = is_pattern(a) ? a : b;
  const std::string& name = is_pattern(a) ? b : a;
  return fnmatch(pattern.c_str(), name.c_str(), FNM_NOESCAPE) == 0;
}
}  // namespace

bool partitions_match(const std::vector<std::string>& writer, const std::vector<std::string>& reader) {
  static const std::vector<std::string> kDefault{""};
  const auto& w = writer.empty() ? kDefault : writer;
  const auto& r = reader.empty() ? kDefault : reader;
  for (const std::string& a : w)
    for (const std::string& b : r)
      if (partition_names_match(a, b)) return true;
  return false;
}

}  // namespace tandem::transport
