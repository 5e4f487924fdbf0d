// Internal to the Fast DDS backend (and its tests): the mapping between the neutral QosProfile
// (tandem/transport/qos.hpp) and Fast DDS 2.9's DataWriterQos / DataReaderQos, both ways.
//
// to_*_qos() consumes a profile and produces a complete vendor QoS: every policy the profile
// names is set explicitly (Fast's defaults differ from Cyclone's and from the DDS spec, e.g.
// writers default to TRANSIENT_LOCAL and resource limits to 5000/10/400), plus the vendor-only
// knobs of qos/vendor/fastdds.json. A profile Fast DDS cannot honour exactly throws
// TransportError naming the profile, the topic and the policy; nothing is silently adjusted.
//
// from_*_qos() reads a vendor QoS (from the created entity's get_qos()) back into a profile, so a
// test compares what Fast DDS really holds with what the profile file says.
#pragma once
#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "tandem/transport/qos.hpp"

namespace tandem::transport::fastdds_detail {

/// What the mapping needs besides the profile: names for error messages and the type's maximum
/// serialized size (for the history memory policy).
struct QosContext {
  std::string topic;
  std::string type_name;
  uint64_t max_serialized_bytes = 0;
};

/// Throws TransportError if Fast DDS 2.9 cannot honour `profile` exactly.
void validate_profile(const QosProfile& profile, const QosContext& ctx);

eprosima::fastdds::dds::DataWriterQos to_writer_qos(const QosProfile& profile, const QosContext& ctx);
eprosima::fastdds::dds::DataReaderQos to_reader_qos(const QosProfile& profile, const QosContext& ctx);

/// Reads the vendor QoS back. Throws TransportError if the vendor QoS holds something the neutral
/// profile cannot express (e.g. TRANSIENT durability), naming the policy.
QosProfile from_writer_qos(const eprosima::fastdds::dds::DataWriterQos& qos, const std::string& profile_name);
QosProfile from_reader_qos(const eprosima::fastdds::dds::DataReaderQos& qos, const std::string& profile_name);

/// Nanoseconds <-> Fast DDS Duration_t (kInfiniteNs <-> c_TimeInfinite). to_duration throws
/// for negative or unrepresentable values, naming `what`.
eprosima::fastrtps::Duration_t to_duration(int64_t ns, const std::string& what);
int64_t from_duration(const eprosima::fastrtps::Duration_t& d);

}  // namespace tandem::transport::fastdds_detail
