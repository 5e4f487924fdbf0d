#include "cyclonedds_security.hpp"

#include <string>

namespace tandem::transport::cyclonedds {

void set_security_properties(dds_qos_t* qos, const security::IdentityFiles& f) {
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
