// components/security: the PKI made with openssl and checked with libcrypto, and the errors a
// secured run gives for a missing or expired certificate, a bad signature and a permissions
// file that does not match what the deployment needs.
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tandem/security/pki.hpp"

namespace fs = std::filesystem;
using namespace tandem::security;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

PkiSpec small_spec() {
  PkiSpec spec;
  spec.governance = {{"encrypt", "ENCRYPT", "ENCRYPT", "ENCRYPT", "ENCRYPT"}};
  spec.identities = {{"writer.lower", "writer", HandshakeHalf::Lower, {"tandem/velocity_command"}, {"*"}},
                     {"writer.upper", "writer", HandshakeHalf::Upper, {"tandem/velocity_command"}, {"*"}},
                     {"reader", "reader", HandshakeHalf::Any, {}, {"*"}}};
  return spec;
}

class Pki : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tandem-pki-test-" + std::to_string(getpid()));
    rogue_ = dir_.string() + "-other-ca";
    create_pki(dir_.string(), small_spec());
    create_pki(rogue_.string(), small_spec());
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    fs::remove_all(rogue_);
  }
  /// A fresh copy of the good PKI to damage.
  fs::path copy(const std::string& name) {
    const fs::path d = dir_.string() + "-" + name;
    fs::remove_all(d);
    fs::copy(dir_, d);
    return d;
  }
  static std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const SecurityError& e) {
      return e.what();
    }
    return "(no error)";
  }
  static inline fs::path dir_, rogue_;
};

TEST_F(Pki, MadeFilesCheckAndNameTheSubject) {
  const IdentitySpec want = small_spec().identities[0];
  const IdentityFiles f = check_identity(dir_.string(), "writer.lower", "encrypt", &want);
  EXPECT_EQ(f.identity_certificate, (dir_ / "writer.lower.cert.pem").string());
  EXPECT_EQ(f.governance, (dir_ / "governance-encrypt.p7s").string());
  const std::string subject = certificate_subject(f.identity_certificate);
  EXPECT_EQ(subject.rfind("CN=writer,OU=n", 0), 0u) << subject;
  EXPECT_NE(read(dir_ / "writer.lower.permissions.xml").find("<subject_name>" + subject + "</subject_name>"),
            std::string::npos);
  EXPECT_NE(read(dir_ / "governance-encrypt.xml").find("<allow_unauthenticated_participants>false"), std::string::npos);
}

TEST_F(Pki, HandshakeHalvesAreWhereAsked) {
  // The adjusted GUID's first byte is 0x80 | hash[0] >> 1: lower half < 0xc0 <= upper half.
  EXPECT_LT(subject_hash_byte((dir_ / "writer.lower.cert.pem").string()), 0x80);
  EXPECT_GE(subject_hash_byte((dir_ / "writer.upper.cert.pem").string()), 0x80);
  EXPECT_LT(subject_hash_byte((rogue_ / "writer.lower.cert.pem").string()), 0x80);
}

TEST_F(Pki, AWriterWithoutPublishRuleHasNone) {
  const std::string xml = read(dir_ / "reader.permissions.xml");
  EXPECT_EQ(xml.find("<publish>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
}

TEST_F(Pki, MissingCertificateIsNamed) {
  const fs::path d = copy("missing");
  fs::remove(d / "writer.lower.cert.pem");
  const std::string e = error_of([&] { check_identity(d.string(), "writer.lower", "encrypt"); });
  EXPECT_NE(e.find("writer.lower.cert.pem: missing"), std::string::npos) << e;
  fs::remove_all(d);
}

TEST_F(Pki, ExpiredCertificateIsNamedWithItsDate) {
  const fs::path d = copy("expired");
  // Re-issue the certificate by the same CA, valid from 3 days ago to yesterday.
  const std::string cert_path = (d / "writer.lower.cert.pem").string();
  FILE* cf = std::fopen(cert_path.c_str(), "r");
  X509* cert = PEM_read_X509(cf, nullptr, nullptr, nullptr);
  std::fclose(cf);
  FILE* kf = std::fopen((d / "ca.key.pem").c_str(), "r");
  EVP_PKEY* ca_key = PEM_read_PrivateKey(kf, nullptr, nullptr, nullptr);
  std::fclose(kf);
  ASSERT_TRUE(cert && ca_key);
  X509_gmtime_adj(X509_getm_notBefore(cert), -3 * 86400);
  X509_gmtime_adj(X509_getm_notAfter(cert), -86400);
  ASSERT_GT(X509_sign(cert, ca_key, EVP_sha256()), 0);
  cf = std::fopen(cert_path.c_str(), "w");
  PEM_write_X509(cf, cert);
  std::fclose(cf);
  X509_free(cert);
  EVP_PKEY_free(ca_key);
  const std::string e = error_of([&] { check_identity(d.string(), "writer.lower", "encrypt"); });
  EXPECT_NE(e.find("writer.lower.cert.pem: certificate expired on "), std::string::npos) << e;
  fs::remove_all(d);
}

TEST_F(Pki, AlteredPermissionsHaveABadSignature) {
  const fs::path d = copy("altered");
  std::string p7s = read(d / "reader.permissions.p7s");
  const auto at = p7s.find("<topic>*</topic>");
  ASSERT_NE(at, std::string::npos);
  // The reader tries to grant itself a publish rule after signing.
  p7s.replace(at, 16, "<topic>*</topic></topics></subscribe><publish><topics><topic>*</topic>");
  std::ofstream(d / "reader.permissions.p7s") << p7s;
  const std::string e = error_of([&] { check_identity(d.string(), "reader", "encrypt"); });
  EXPECT_NE(e.find("reader.permissions.p7s: bad signature"), std::string::npos) << e;
  fs::remove_all(d);
}

TEST_F(Pki, CertificateOfAnotherCaIsRefused) {
  const fs::path d = copy("foreign-cert");
  fs::copy_file(rogue_ / "writer.lower.cert.pem", d / "writer.lower.cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(rogue_ / "writer.lower.key.pem", d / "writer.lower.key.pem", fs::copy_options::overwrite_existing);
  const std::string e = error_of([&] { check_identity(d.string(), "writer.lower", "encrypt"); });
  EXPECT_NE(e.find("bad signature: not issued by the identity CA"), std::string::npos) << e;
  fs::remove_all(d);
}

TEST_F(Pki, PermissionsSignedByAnotherCaAreRefused) {
  const fs::path d = copy("foreign-perm");
  fs::copy_file(rogue_ / "governance-encrypt.p7s", d / "governance-encrypt.p7s", fs::copy_options::overwrite_existing);
  const std::string e = error_of([&] { check_identity(d.string(), "writer.lower", "encrypt"); });
  EXPECT_NE(e.find("governance-encrypt.p7s: bad signature"), std::string::npos) << e;
  fs::remove_all(d);
}

TEST_F(Pki, PermissionsOfAnotherDeploymentNameTheTopic) {
  IdentitySpec want = small_spec().identities[0];
  want.publish.push_back("tandem/reference");
  const std::string e = error_of([&] { check_identity(dir_.string(), "writer.lower", "encrypt", &want); });
  EXPECT_NE(e.find("does not match the deployment: its publish rule lacks 'tandem/reference'"), std::string::npos) << e;
  want = small_spec().identities[0];
  want.publish.clear();
  const std::string e2 = error_of([&] { check_identity(dir_.string(), "writer.lower", "encrypt", &want); });
  EXPECT_NE(e2.find("grants 'tandem/velocity_command', which this deployment does not"), std::string::npos) << e2;
}

TEST_F(Pki, MissingDirectoryIsNamed) {
  const std::string e = error_of([&] { check_identity("/nonexistent/pki", "writer.lower", "encrypt"); });
  EXPECT_NE(e.find("/nonexistent/pki: no such directory"), std::string::npos) << e;
}

}  // namespace
