// Cyclone DDS 0.10's iceoryx shared memory: when a domain uses it, its configuration fragment,
// and the RouDi configuration that tandem launch runs the daemon with.
//
// Consumes a NetworkConfig, whether the participant is secured and the Cyclone type registry;
// produces SharedMemory XML for dds_create_domain and a RouDi TOML. What Cyclone 0.10.2 itself
// decides (dds_writer.c / dds_reader.c dds_*_support_shm): a writer or reader takes the iceoryx
// path only with AUTOMATIC liveliness, infinite deadline, KEEP_LAST history, VOLATILE or
// TRANSIENT_LOCAL durability (transient-local writers only with a durability_service depth of
// at most iceoryx's MAX_PUBLISHER_HISTORY, 16 in Debian's iceoryx 2.0.3) and ignore_local
// none; fixed-size types are copied as C structs, the others serialized into the chunk. A
// reader's iceoryx queue holds min(depth, 256) samples. Everything else, and every peer in
// another process without iceoryx, goes over UDP as before.
//
// Internal to the Cyclone backend (and its tests).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "tandem/transport/transport.hpp"

namespace tandem::transport::cyclonedds {

/// Whether a participant with `net` uses iceoryx: same-host shared memory allowed
/// (NetworkConfig::same_host_shared_memory), a RouDi running for the run
/// (NetworkConfig::shared_memory_daemon), and not secured: Cyclone 0.10.2 hands iceoryx the
/// plain sample (DDS Security protects only RTPS messages) and its iceoryx readers check no
/// permissions, so a secured participant stays on the protected UDP path.
bool uses_shared_memory(const NetworkConfig& net, bool secured);

/// SharedMemory/Enable with the iceoryx service prefix "tandem_d<domain>": iceoryx matches
/// publishers and subscribers by (prefix, type, topic) alone, so without the domain in the
/// prefix two runs on different domains sharing one RouDi would receive each other's samples.
std::string shared_memory_config_xml(uint32_t domain_id);

/// RouDi's configuration for `processes` processes: one mempool per distinct chunk size of the
/// fixed-size types (C struct + iceoryx and Cyclone headers), each with chunks for a full
/// reader queue in every process; and a ladder of 64 KiB, 1 MiB and 4 MiB chunks for the
/// variable-size types (strings, sequences: serialized into the chunk).
std::string roudi_config_toml(std::size_t processes);

}  // namespace tandem::transport::cyclonedds
