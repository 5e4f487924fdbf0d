// Internal to the Fast DDS backend and its tests (never a public header): access to the vendor
// entities behind the neutral API, so tests can check what Fast DDS really holds (participant
// transports and peers, vendor-only writer knobs) beyond what QosProfile can express.
#pragma once
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "tandem/transport/transport.hpp"

namespace tandem::transport::fastdds_detail {

/// The vendor QoS of a Fast DDS participant, writer or reader made by make_fastdds_participant,
/// read from the entity (get_qos()). Throws TransportError if the object is not a Fast DDS one.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(Participant& participant);
eprosima::fastdds::dds::DataWriterQos writer_qos(ErasedWriter& writer);
eprosima::fastdds::dds::DataReaderQos reader_qos(ErasedReader& reader);

/// Runs the process-wide set-up (environment hygiene, XML profiles, library settings) that
/// make_fastdds_participant runs before the DomainParticipantFactory is first used.
void init_fastdds_once();

}  // namespace tandem::transport::fastdds_detail
