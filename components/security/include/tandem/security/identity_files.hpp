// The files one secured DDS participant needs (DDS-Security 1.1 builtin plugins), as checked
// by tandem::security::check_identity and handed to a transport backend in ParticipantOptions.
// Absolute paths; the backends turn them into their vendor's properties (file: URIs).
#pragma once
#include <string>

namespace tandem::security {

struct IdentityFiles {
  std::string identity_ca;           // PEM, the CA that issued every identity
  std::string identity_certificate;  // PEM, this participant's certificate
  std::string private_key;           // PEM, its key (no password)
  std::string permissions_ca;        // PEM, the CA that signed governance and permissions
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions of this identity
};

}  // namespace tandem::security
