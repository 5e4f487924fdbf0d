// QosProfile <-> Cyclone dds_qos_t (dds-runtime.md B.3.3).
//
// Consumes a vendor-neutral QosProfile; produces the dds_qos_t for a writer or a reader, with
// every policy set explicitly (Cyclone's defaults differ per entity kind, B.0 item 4), plus the
// Cyclone-specific musts:
// - durability_service mirrors the transient-local depth (KEEP_LAST durability_service_depth):
//   Cyclone 0.10 serves late joiners from durability_service.history, not from history (B.1.4);
// - data representation pinned to XCDR1 (with @final types, B.1.2 item 8);
// - latency budget 0 (a non-zero budget switches Cyclone to its asynchronous write path, B.1.4).
// A value Cyclone cannot honour (unknown enumerator, non-XCDR1 representation, out-of-range or
// inconsistent numbers that Cyclone would reject) throws TransportError naming the profile and
// the policy; nothing is silently defaulted.
//
// Readback goes the other way, from dds_get_qos on the created entity. Writer-only policies
// (lifespan, durability_service) are not part of a Cyclone reader's QoS (DDS_READER_QOS_MASK;
// the DDS spec makes them Topic/DataWriter policies): a reader's readback reports them as
// absent, i.e. with the DDS defaults (lifespan infinite, durability_service depth 1).
//
// Internal to the Cyclone backend (and its tests): includes Cyclone headers.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "dds/dds.h"
#include "tandem/transport/qos.hpp"

namespace tandem::transport::cyclonedds {

enum class EntityRole { Writer, Reader };

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// Throws TransportError("cyclonedds: QoS profile '<name>', policy '<policy>': ...") for the
/// first value Cyclone cannot honour.
void validate_for_cyclone(const QosProfile& profile);

/// Validates, then builds the entity QoS.
QosPtr make_dds_qos(const QosProfile& profile, EntityRole role);

/// Reads a dds_qos_t (from dds_get_qos) back into a QosProfile; `name` is copied (not a vendor
/// value). Throws TransportError if Cyclone reports something a QosProfile cannot express
/// (e.g. a data representation other than exactly XCDR1, a policy kind outside the enum).
QosProfile read_dds_qos(const dds_qos_t* qos, EntityRole role, const std::string& name);

/// dds_get_qos on the entity, then read_dds_qos.
QosProfile readback_qos(dds_entity_t entity, EntityRole role, const std::string& name);

/// The PARTITION of a publisher or subscriber (empty: the default partition).
std::vector<std::string> readback_partitions(dds_entity_t group);

}  // namespace tandem::transport::cyclonedds
