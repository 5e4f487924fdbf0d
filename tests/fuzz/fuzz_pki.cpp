// libFuzzer target: the DDS Security file checks (security::check_identity, what every secured
// run does before it opens a participant, and certificate_subject). A PKI of one identity is made
// once with `tandem security init`'s create_pki; each input then replaces one of its files. The
// first byte picks which: the CA certificate, the identity's certificate, its private key, the
// signed governance, the signed permissions (all as raw bytes), or the permissions XML, which the
// target signs with the CA's key first (so the grant parser sees arbitrary XML behind a valid
// signature). Oracle: a rejection is a SecurityError naming the replaced file; an accepted
// identity has the grant it was made with.
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "tandem/security/pki.hpp"

using namespace tandem;
namespace fs = std::filesystem;

namespace {

security::IdentitySpec identity() {
  return {"fuzz", "fuzz", security::HandshakeHalf::Any, {"tandem/velocity_command"}, {"*"}, {}};
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Pki {
  fuzz::Scratch scratch{"pki", ""};
  fs::path dir = scratch.root() / "pki";
  X509* ca = nullptr;
  EVP_PKEY* ca_key = nullptr;
  Pki() {
    security::PkiSpec spec;
    spec.governance = {{"encrypt", "ENCRYPT", "ENCRYPT", "ENCRYPT", "ENCRYPT"}};
    spec.identities = {identity()};
    security::create_pki(dir.string(), spec);
    BIO* b = BIO_new_file((dir / "ca.cert.pem").c_str(), "r");
    ca = PEM_read_bio_X509(b, nullptr, nullptr, nullptr);
    BIO_free(b);
    b = BIO_new_file((dir / "ca.key.pem").c_str(), "r");
    ca_key = PEM_read_bio_PrivateKey(b, nullptr, nullptr, nullptr);
    BIO_free(b);
    if (!ca || !ca_key) fuzz::fuzz_fail("cannot read the CA made by create_pki");
    (void)security::check_identity(dir.string(), "fuzz", "encrypt");  // the PKI as made is good
  }
  /// `xml` S/MIME clear-signed by the CA, as `openssl smime -sign -text` writes it.
  std::string sign(const std::string& xml) const {
    BIO* in = BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size()));
    PKCS7* p7 = PKCS7_sign(ca, ca_key, nullptr, in, PKCS7_TEXT | PKCS7_DETACHED);
    BIO_free(in);
    if (!p7) return {};
    in = BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size()));
    BIO* out = BIO_new(BIO_s_mem());
    SMIME_write_PKCS7(out, p7, in, PKCS7_TEXT | PKCS7_DETACHED);
    char* p = nullptr;
    const long n = BIO_get_mem_data(out, &p);
    std::string s(p, static_cast<std::size_t>(n));
    BIO_free(out);
    BIO_free(in);
    PKCS7_free(p7);
    return s;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const Pki pki;
  if (size < 1) return 0;
  static const char* const kFiles[] = {"ca.cert.pem", "fuzz.cert.pem", "fuzz.key.pem", "governance-encrypt.p7s",
                                       "fuzz.permissions.p7s", "fuzz.permissions.p7s"};
  const std::size_t which = data[0] % 6;
  const fs::path file = pki.dir / kFiles[which];
  const std::string original = read_text(file);
  if (which == 5) {
    const std::string signed_text = pki.sign(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
    if (signed_text.empty()) return 0;
    fuzz::write_file(file, reinterpret_cast<const uint8_t*>(signed_text.data()), signed_text.size());
  } else {
    fuzz::write_file(file, data + 1, size - 1);
  }
  const security::IdentitySpec want = identity();
  try {
    (void)security::check_identity(pki.dir.string(), "fuzz", "encrypt", &want);
  } catch (const security::SecurityError& e) {
    fuzz::expect_names(e, kFiles[which]);
  }
  if (which <= 1) {
    try {
      (void)security::certificate_subject(file.string());
      (void)security::subject_hash_byte(file.string());
    } catch (const security::SecurityError& e) {
      fuzz::expect_names(e, kFiles[which]);
    }
  }
  fuzz::write_file(file, reinterpret_cast<const uint8_t*>(original.data()), original.size());
  return 0;
}
