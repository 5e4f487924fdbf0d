// Internal: what each compiled-in backend provides to the factory (transport.cpp): its
// participant factory, its library version and its capabilities. Components never include it.
#pragma once
#include <memory>

#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::transport {

std::unique_ptr<Participant> make_local_participant(const ParticipantOptions& options);
VendorCapabilities local_capabilities();
#ifdef TANDEM_HAVE_FASTDDS
std::unique_ptr<Participant> make_fastdds_participant(const ParticipantOptions& options);
const char* fastdds_library_version();
VendorCapabilities fastdds_capabilities();
#endif
#ifdef TANDEM_HAVE_CYCLONEDDS
std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantOptions& options);
const char* cyclonedds_library_version();
VendorCapabilities cyclonedds_capabilities();
std::string cyclonedds_roudi_config(std::size_t processes);
#endif

}  // namespace tandem::transport
