// The files one secured DDS participant needs (DDS-Security 1.1 builtin plugins: PKI-DH
// authentication, Permissions access control, AES-GCM-GMAC cryptography), handed to a backend
// in ParticipantOptions::security. Absolute paths; each backend turns them into its vendor's
// properties (file: URIs). components/security makes and checks these files.
#pragma once
#include <string>

namespace tandem::transport {

struct IdentityFiles {
  std::string identity_ca;           // PEM, the CA that issued every identity
  std::string identity_certificate;  // PEM, this participant's certificate
  std::string private_key;           // PEM, its key (no password)
  std::string permissions_ca;        // PEM, the CA that signed governance and permissions
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions of this identity
};

}  // namespace tandem::transport
