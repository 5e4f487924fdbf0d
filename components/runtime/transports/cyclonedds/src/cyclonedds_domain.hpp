// The Cyclone domain configuration and the process-wide domain table.
//
// Consumes a NetworkConfig; produces the configuration string handed to dds_create_domain:
// a network fragment built here (interface, multicast, unicast peers, participant indices)
// followed by the vendor knobs of qos/vendor/cyclonedds.xml (compiled in). Because the domain
// is created explicitly with this string, Cyclone never reads CYCLONEDDS_URI (it only does so
// for domains that dds_create_participant creates implicitly).
//
// Network defaults (dds-runtime.md "Network hygiene", A.2.2 fix A + fix B together):
// - NetworkInterface address="127.0.0.1" multicast="true": Linux lo has no IFF_MULTICAST, so
//   Cyclone would otherwise fall back to unicast; multicast on lo lets it hear Fast DDS's SPDP.
// - Peers 127.0.0.1 with ParticipantIndex auto: unicast SPDP to the well-known ports of every
//   participant index on the host, so discovery also works without multicast.
// - MaxAutoParticipantIndex kMaxAutoParticipantIndex (Cyclone default 9): one host runs one
//   process per component plus tools, >= 12 participants per domain.
//
// One Cyclone domain per id exists per process. The first participant creates it; later ones
// (same id, same configuration) share it; a different configuration for an id already in use is
// an error. The last participant to leave deletes it.
//
// Internal to the Cyclone backend (and its tests): includes Cyclone headers.
#pragma once
#include <cstdint>
#include <string>

#include "dds/dds.h"
#include "tandem/transport/transport.hpp"

namespace tandem::transport::cyclonedds {

inline constexpr int kMaxAutoParticipantIndex = 40;

/// The vendor knobs file, as compiled in (qos/vendor/cyclonedds.xml).
const std::string& vendor_config_xml();

/// The network fragment for `net`. Throws TransportError for an address that is not a plain
/// host address or interface name.
std::string network_config_xml(const NetworkConfig& net);

/// network_config_xml(net) + "," + vendor_config_xml(): what dds_create_domain gets; with
/// `batch_writes` also Internal/WriteBatch (a writer's samples wait for dds_write_flush); with
/// `shared_memory` also SharedMemory for domain `domain_id` (cyclonedds_shm.hpp).
std::string domain_config(const NetworkConfig& net, bool batch_writes = false, bool shared_memory = false,
                          uint32_t domain_id = 0);

/// A reference to the process's Cyclone domain `id`, created on first use. WriteBatch is a
/// domain setting in Cyclone 0.10 (no per-writer QoS), so every participant of a process on
/// one domain batches, or none does: a second lease that differs is refused. The same holds for
/// iceoryx (uses_shared_memory(net, secured)).
class DomainLease {
 public:
  DomainLease(uint32_t id, const NetworkConfig& net, bool batch_writes = false, bool secured = false);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  uint32_t id() const { return id_; }
  /// The configuration the domain was created with.
  const std::string& config() const { return config_; }

 private:
  uint32_t id_;
  std::string config_;
};

}  // namespace tandem::transport::cyclonedds
