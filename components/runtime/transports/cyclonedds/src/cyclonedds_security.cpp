#include "cyclonedds_security.hpp"

#include <string>

#include "backends.hpp"
#include "cyclonedds_vendor_xml.hpp"  // generated: kShmDefaultOn

namespace tandem::transport {

// Cyclone DDS 0.10 as packaged by Debian 12 fails as the replier of a handshake that Fast DDS
// 2.9.1 starts ("Failed to convert octet sequence to ASN1 integer": Fast writes its DH public
// key as raw bytes where Cyclone expects ASN.1), and succeeds as initiator. A mixed secured run
// therefore gives Cyclone the identities that sort lower (dds-runtime.md B.4.3, experiment E3).
VendorCapabilities cyclonedds_capabilities() {
  VendorCapabilities c;
  c.must_initiate_mixed_secure_handshakes = true;
  // iceoryx (cyclonedds_shm.hpp): qos/vendor/cyclonedds.json says whether by default.
  c.shared_memory_needs_roudi = true;
  c.shared_memory_daemon_default_on = cyclonedds::kShmDefaultOn;
  c.roudi_config = cyclonedds_roudi_config;
  return c;
}

}  // namespace tandem::transport

namespace tandem::transport::cyclonedds {

void set_security_properties(dds_qos_t* qos, const IdentityFiles& f) {
  auto set = [qos](const char* name, const std::string& value) { dds_qset_prop(qos, name, value.c_str()); };
  const auto uri = [](const std::string& path) { return "file:" + path; };
  set("dds.sec.auth.library.path", "dds_security_auth");
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.access.library.path", "dds_security_ac");
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.crypto.library.path", "dds_security_crypto");
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  set("dds.sec.auth.identity_ca", uri(f.identity_ca));
  set("dds.sec.auth.identity_certificate", uri(f.identity_certificate));
  set("dds.sec.auth.private_key", uri(f.private_key));
  set("dds.sec.access.permissions_ca", uri(f.permissions_ca));
  set("dds.sec.access.governance", uri(f.governance));
  set("dds.sec.access.permissions", uri(f.permissions));
}

}  // namespace tandem::transport::cyclonedds
