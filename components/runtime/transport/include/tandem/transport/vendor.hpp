// Vendor selection: which DDS implementations this binary holds, how they are named on the
// command line and in TANDEM_DDS, and what each can do where callers must plan around it.
// Implemented by the factory (transport.cpp); each backend defines its own capabilities
// (components/runtime/transports/<vendor>/).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::transport {

/// Local is 0: a value-initialized Vendor{} (ParticipantOptions' default) is the in-process
/// backend. The underlying type stays int, as transport.hpp declares it opaquely.
enum class Vendor : int { Local = 0, FastDds, CycloneDds };

/// "local", "fastdds", "cyclonedds" -> Vendor; nullopt for anything else.
std::optional<Vendor> parse_vendor(std::string_view text);
const char* to_string(Vendor v);
/// The vendor library this binary was built against, from its own headers ("Fast DDS 2.9.1",
/// "Cyclone DDS 0.10.2"; "in-process" for the local transport), for recordings' metadata.
std::string vendor_version(Vendor v);
/// The vendors compiled into this binary.
std::vector<Vendor> available_vendors();
/// TANDEM_DDS if set (error if it names no compiled-in vendor), otherwise `fallback`.
Vendor vendor_from_env(Vendor fallback);

/// What a vendor's backend cannot do that a caller has to plan around. The values are defined
/// by each backend, beside the code they describe.
struct VendorCapabilities {
  /// In a secured run mixed with another vendor, this vendor's participants must be the ones
  /// that start every DDS Security handshake with the other vendor's. Both vendors let the side
  /// with the lower adjusted GUID initiate, so such a vendor's identities must sort into the
  /// lower half of that order (dds-runtime.md B.4.3). False: it works in either role.
  bool must_initiate_mixed_secure_handshakes = false;
  /// Its shared memory between the processes of one machine needs iceoryx's RouDi daemon
  /// (NetworkConfig::shared_memory_daemon); `shared_memory_daemon_default_on`: its vendor file
  /// turns that shared memory on by default. `roudi_config`: RouDi's configuration (TOML) with
  /// mempools for every topic type, sized for `processes` processes of one run.
  bool shared_memory_needs_roudi = false;
  bool shared_memory_daemon_default_on = false;
  std::string (*roudi_config)(std::size_t processes) = nullptr;
};

/// The capabilities of `v`. Throws TransportError for a vendor not compiled into this binary.
VendorCapabilities vendor_capabilities(Vendor v);

}  // namespace tandem::transport
