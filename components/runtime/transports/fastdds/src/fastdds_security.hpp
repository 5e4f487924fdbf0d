// DDS Security for Fast DDS 2.9 participants: the builtin plugins' participant properties from
// one identity's files (dds-runtime.md B.4.2). Internal to the Fast DDS backend.
#pragma once
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "tandem/transport/security.hpp"

namespace tandem::transport::fastdds_detail {

/// Adds dds.sec.{auth,access,crypto}.* properties to `pq` (file:// URIs). Note the 2.9 docs
/// error B.4.2 names: the access plugin is selected by dds.sec.access.plugin.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& pq, const IdentityFiles& files);

}  // namespace tandem::transport::fastdds_detail
