// Internal: the factories of the compiled-in vendor backends. Only transport.cpp includes
// this; components never do.
#pragma once
#include <memory>

#include "tandem/transport/transport.hpp"

namespace tandem::transport {

std::unique_ptr<Participant> make_local_participant(const ParticipantOptions& options);
#ifdef TANDEM_HAVE_FASTDDS
std::unique_ptr<Participant> make_fastdds_participant(const ParticipantOptions& options);
const char* fastdds_library_version();
#endif
#ifdef TANDEM_HAVE_CYCLONEDDS
std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantOptions& options);
const char* cyclonedds_library_version();
#endif

}  // namespace tandem::transport
