// DDS rules over the neutral QosProfile, shared by every backend and by the QoS loader:
// - qos_inconsistency: a profile whose policies contradict each other (DDS "inconsistent
//   policy", e.g. KEEP_LAST depth above max_samples_per_instance). Both vendors refuse those
//   at entity creation; the local backend refuses them the same way.
// - rxo_mismatch: DDS "requested vs offered" matching (DDS 1.4 section 2.2.3), for the
//   policies QosProfile carries. An incompatible writer/reader pair does not match and both
//   sides count incompatible_qos. Used by the local backend, and by the wire matrix to
//   check that its expected outcomes follow from the profiles.
// Consumes: QosProfile values. Produces: nullopt, or a message naming the policy at fault.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "tandem/transport/qos.hpp"

namespace tandem::transport {

/// Nullopt if `q` is self-consistent, otherwise "policy.field: why" for the first fault.
std::optional<std::string> qos_inconsistency(const QosProfile& q);

/// Nullopt if a writer offering `offered` matches a reader requesting `requested`, otherwise
/// the first incompatible policy and why ("reliability: writer BEST_EFFORT < reader RELIABLE").
/// Checked: reliability kind, durability kind, deadline period, liveliness kind and lease,
/// data representation.
std::optional<std::string> rxo_mismatch(const QosProfile& offered, const QosProfile& requested);

/// Whether a writer in partitions `writer` and a reader in `reader` share a partition (the rule
/// at QosProfile::partitions; an empty list is the default partition ""). A partition mismatch
/// is no incompatible QoS: the pair simply does not match.
bool partitions_match(const std::vector<std::string>& writer, const std::vector<std::string>& reader);

/// Equality of the policies a DDS DataReader has. A reader's QoS has no lifespan and no
/// durability_service (DDS 1.4 2.2.3: both are topic/writer policies; the reader applies the
/// writer's lifespan), so a vendor reads them back from a reader as its defaults.
bool same_reader_policies(const QosProfile& a, const QosProfile& b);

/// Human-readable names of the enumerators ("RELIABLE", "TRANSIENT_LOCAL", ...).
const char* to_string(Reliability v);
const char* to_string(HistoryKind v);
const char* to_string(Durability v);
const char* to_string(LivelinessKind v);
const char* to_string(DataRepresentation v);

/// One line per policy ("reliability=RELIABLE(max_blocking=100000000ns) history=KEEP_LAST(8) ..."),
/// for error messages and test failure output.
std::string describe(const QosProfile& q);

}  // namespace tandem::transport
