#include "fastdds_security.hpp"

#include "backends.hpp"

namespace tandem::transport {

// Fast DDS 2.9.1 replies to the handshakes Cyclone DDS 0.10 starts; the other way round fails
// on Cyclone's side, so the Cyclone backend is the one that must initiate (dds-runtime.md B.4.3).
VendorCapabilities fastdds_capabilities() { return {}; }

}  // namespace tandem::transport

namespace tandem::transport::fastdds_detail {

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& pq, const IdentityFiles& f) {
  auto& props = pq.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  const auto uri = [](const std::string& path) { return "file://" + path; };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace tandem::transport::fastdds_detail
