// DDS Security for Cyclone DDS 0.10 participants: the builtin plugins configured by participant
// QoS properties (dds-runtime.md B.4.2, "security by QoS"), so that participants of one process
// can hold different identities and the domain configuration stays the network's alone.
// Internal to the Cyclone backend.
#pragma once
#include "dds/dds.h"
#include "tandem/transport/security.hpp"

namespace tandem::transport::cyclonedds {

/// Sets dds.sec.{auth,access,crypto}.* on `qos` (file: URIs). Debian's libddsc finds the
/// plugins (libdds_security_{auth,ac,crypto}.so in libddsc0debian/) by their plain names.
void set_security_properties(dds_qos_t* qos, const IdentityFiles& files);

}  // namespace tandem::transport::cyclonedds
