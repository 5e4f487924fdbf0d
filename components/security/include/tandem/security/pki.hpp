// A test PKI for DDS Security (OMG DDS-Security 1.1 builtin plugins: PKI-DH authentication,
// Permissions access control) and its signed documents, made with `openssl` and checked with
// libcrypto. This library knows files, X.509 and XML documents only: no DDS vendor, no topic
// table, no deployment. The composition root (components/app/src/security_plan.cpp) decides
// which identities exist and what each may publish; the transport backends turn the files of one
// identity into their vendor's properties.
//
// Produces, in one directory (dds-runtime.md B.4.4):
//   ca.cert.pem, ca.key.pem              one ECDSA P-256 CA, Identity CA and Permissions CA at once
//   <identity>.cert.pem, .key.pem        one ECDSA P-256 identity per participant
//   <identity>.permissions.xml, .p7s     its grant (default DENY), S/MIME clear-signed by the CA
//   governance-<variant>.xml, .p7s       domain-wide protection kinds, signed by the CA
//   pki.json                             what was made: identities, subjects, variants
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/transport/security.hpp"

namespace tandem::security {

/// check_identity's result: the transport API's files of one secured participant.
using transport::IdentityFiles;

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Both builtin authentication plugins let the participant with the lower adjusted GUID start
/// the handshake; that GUID's first byte is 0x80 | SHA-256(DER(subject))[0] >> 1
/// (dds-runtime.md B.4.3). `Lower`/`Upper` pin an identity's subject into one half of that
/// order (by a nonce in its OU), so that the composition root can decide who initiates.
enum class HandshakeHalf { Any, Lower, Upper };
const char* to_string(HandshakeHalf h);

struct IdentitySpec {
  std::string name;                    // file stem and CN, e.g. "tandem-heli1.lower"
  std::string common_name;             // CN of the subject (the participant's name)
  HandshakeHalf half = HandshakeHalf::Any;
  std::vector<std::string> publish;    // topic names (fnmatch patterns allowed)
  std::vector<std::string> subscribe;  // topic names; "*" = every topic
  /// A topic whose publishing and subscribing are limited to partitions (permissions restrict
  /// partitions, not key values). Each becomes an allow_rule of its own, written before the
  /// rule of publish/subscribe: Fast DDS 2.9.1 judges an entity by the first rule naming its
  /// topic, and checks each of its partitions against every criteria of that rule, whatever
  /// their topics (Permissions.cpp check_rule); Cyclone 0.10 wants one criteria that holds
  /// both the topic and every partition (access_control.c is_readwrite_allowed_by_permissions).
  struct PartitionRule {
    std::string topic;
    std::vector<std::string> publish;    // partitions it may publish in; {} = it may not publish
    std::vector<std::string> subscribe;  // partitions it may subscribe in ("" = default); {} = none
  };
  std::vector<PartitionRule> partition_rules;
};

/// Protection of user data and submessages in one governance variant. `rtps` protection stays
/// NONE: the cross-vendor measurements (B.4.3, E3) used NONE and nothing here has tested SIGN.
struct GovernanceVariant {
  std::string name;                  // "encrypt", "sign"
  std::string data_protection;       // NONE | SIGN | ENCRYPT
  std::string metadata_protection;   // NONE | SIGN | ENCRYPT
  std::string discovery_protection;  // NONE | SIGN | ENCRYPT
  std::string liveliness_protection;
};

struct PkiSpec {
  std::vector<IdentitySpec> identities;
  std::vector<GovernanceVariant> governance;
  std::string organisation = "tandem";
  int validity_days = 3650;
};

/// Creates the PKI of `spec` in `dir` (created if missing; existing files of the same names are
/// replaced). Throws SecurityError naming the openssl command that failed and its output.
void create_pki(const std::string& dir, const PkiSpec& spec);

/// The governance document of one variant: authentication required, unauthenticated
/// participants refused, join/read/write access control on, every domain id 0..230 (Cyclone 0.10 rejects a larger bound; test
/// domains are handed out at run time).
std::string governance_xml(const GovernanceVariant& v);
/// The permissions document of one identity with `subject` (RFC 2253, as in the certificate).
std::string permissions_xml(const IdentitySpec& id, const std::string& subject, const std::string& not_before,
                            const std::string& not_after);

/// Checks and returns the files of `identity` with governance `variant` in `dir`:
/// - every file exists (else: "<file>: missing; make it with tandem security init");
/// - the certificate is valid now (not expired, not yet valid), signed by the CA, and its key
///   matches the private key;
/// - governance and permissions are S/MIME-signed by the CA (a bad signature names the file);
/// - the permissions grant names the certificate's subject;
/// - if `expected` is given, the signed grant's rules equal expected.publish/subscribe (a
///   permissions file made for another deployment names the first topic that differs).
IdentityFiles check_identity(const std::string& dir, const std::string& identity, const std::string& variant,
                             const IdentitySpec* expected = nullptr);

/// The subject of a PEM certificate in RFC 2253 form ("CN=...,OU=...,O=...,C=..."), and the
/// first byte of SHA-256 over its DER encoding.
std::string certificate_subject(const std::string& cert_path);
uint8_t subject_hash_byte(const std::string& cert_path);

}  // namespace tandem::security
