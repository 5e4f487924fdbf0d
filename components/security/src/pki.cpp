#include "tandem/security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <sys/wait.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace tandem::security {

namespace fs = std::filesystem;

const char* to_string(HandshakeHalf h) {
  switch (h) {
    case HandshakeHalf::Lower: return "lower";
    case HandshakeHalf::Upper: return "upper";
    case HandshakeHalf::Any: break;
  }
  return "any";
}

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;

std::string openssl_errors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? "no detail" : out;
}

/// Runs `openssl args...` (no shell), returns its combined output; throws on a non-zero exit.
std::string run_openssl(const std::vector<std::string>& args) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw SecurityError("security: pipe() failed");
  const pid_t pid = fork();
  if (pid < 0) throw SecurityError("security: fork() failed");
  if (pid == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    dup2(pipefd[1], STDERR_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    copy.insert(copy.begin(), "openssl");
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp("openssl", argv.data());
    std::perror("security: exec openssl");
    _exit(127);
  }
  close(pipefd[1]);
  std::string output;
  std::array<char, 4096> buf{};
  ssize_t n;
  while ((n = read(pipefd[0], buf.data(), buf.size())) > 0) output.append(buf.data(), static_cast<std::size_t>(n));
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd = "openssl";
    for (const auto& a : args) cmd += " " + a;
    throw SecurityError("security: `" + cmd + "` failed" +
                        (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (is openssl installed?)" : "") + ": " + output);
  }
  return output;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw SecurityError(p.string() + ": cannot write");
}

void require_file(const fs::path& p) {
  if (!fs::exists(p)) throw SecurityError(p.string() + ": missing; make it with `tandem security init`");
}

X509Ptr load_cert(const fs::path& p) {
  require_file(p);
  BioPtr bio(BIO_new_file(p.c_str(), "r"));
  X509Ptr cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) throw SecurityError(p.string() + ": not a PEM certificate (" + openssl_errors() + ")");
  return cert;
}

KeyPtr load_key(const fs::path& p) {
  require_file(p);
  BioPtr bio(BIO_new_file(p.c_str(), "r"));
  KeyPtr key(bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) throw SecurityError(p.string() + ": not a PEM private key without password (" + openssl_errors() + ")");
  return key;
}

std::string subject_of(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string asn1_time_text(const ASN1_TIME* t) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

/// "YYYY-MM-DDThh:mm:ss" (UTC), `days` from now.
std::string iso_utc(int days) {
  const std::time_t t = std::time(nullptr) + static_cast<std::time_t>(days) * 86400;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

/// Verifies an S/MIME clear-signed document against the CA; returns the signed text.
std::string verify_signed(const fs::path& p7s, X509* ca) {
  require_file(p7s);
  BioPtr in(BIO_new_file(p7s.c_str(), "r"));
  BIO* content = nullptr;
  Pkcs7Ptr p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  BioPtr content_owner(content);
  if (!p7) throw SecurityError(p7s.string() + ": not an S/MIME signed document (" + openssl_errors() + ")");
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(p7s.string() + ": bad signature: not signed by the permissions CA, or altered after signing (" +
                        openssl_errors() + ")");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

struct Grant {
  std::string subject;
  std::vector<std::string> publish, subscribe;
};

// A criteria's topic as the deployment check compares it: the name, and its partitions if any.
std::string criteria_text(const std::string& topic, const std::vector<std::string>& partitions) {
  if (partitions.empty()) return topic;
  std::string s = topic + " in partitions [";
  for (std::size_t i = 0; i < partitions.size(); ++i) s += (i ? ", '" : "'") + partitions[i] + "'";
  return s + "]";
}

void topics_under(const tinyxml2::XMLElement* rule, const char* kind, std::vector<std::string>& out) {
  for (auto* k = rule->FirstChildElement(kind); k; k = k->NextSiblingElement(kind)) {
    std::vector<std::string> partitions;
    for (auto* ps = k->FirstChildElement("partitions"); ps; ps = ps->NextSiblingElement("partitions"))
      for (auto* p = ps->FirstChildElement("partition"); p; p = p->NextSiblingElement("partition"))
        partitions.push_back(p->GetText() ? p->GetText() : "");
    for (auto* ts = k->FirstChildElement("topics"); ts; ts = ts->NextSiblingElement("topics"))
      for (auto* t = ts->FirstChildElement("topic"); t; t = t->NextSiblingElement("topic"))
        out.push_back(criteria_text(t->GetText() ? t->GetText() : "", partitions));
  }
}

// What a spec grants, in criteria_text form, per kind.
std::vector<std::string> expected_criteria(const IdentitySpec& id, bool publish) {
  std::vector<std::string> out = publish ? id.publish : id.subscribe;
  for (const auto& r : id.partition_rules) {
    const auto& parts = publish ? r.publish : r.subscribe;
    if (!parts.empty()) out.push_back(criteria_text(r.topic, parts));
  }
  return out;
}

Grant parse_grant(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw SecurityError(file + ": signed content is not XML: " + doc.ErrorStr());
  auto* g = doc.FirstChildElement("dds") ? doc.FirstChildElement("dds")->FirstChildElement("permissions") : nullptr;
  g = g ? g->FirstChildElement("grant") : nullptr;
  if (!g) throw SecurityError(file + ": no dds/permissions/grant element");
  Grant out;
  auto* s = g->FirstChildElement("subject_name");
  out.subject = s && s->GetText() ? s->GetText() : "";
  for (auto* rule = g->FirstChildElement("allow_rule"); rule; rule = rule->NextSiblingElement("allow_rule")) {
    topics_under(rule, "publish", out.publish);
    topics_under(rule, "subscribe", out.subscribe);
  }
  std::sort(out.publish.begin(), out.publish.end());
  std::sort(out.subscribe.begin(), out.subscribe.end());
  return out;
}

std::string first_difference(const std::vector<std::string>& have, std::vector<std::string> want) {
  std::sort(want.begin(), want.end());
  for (const auto& t : want)
    if (!std::binary_search(have.begin(), have.end(), t)) return "lacks '" + t + "'";
  for (const auto& t : have)
    if (!std::binary_search(want.begin(), want.end(), t)) return "grants '" + t + "', which this deployment does not";
  return {};
}

}  // namespace

std::string governance_xml(const GovernanceVariant& v) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      <domains><id_range><min>0</min><max>230</max></id_range></domains>\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" << v.discovery_protection << "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" << v.liveliness_protection << "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>" << v.metadata_protection << "</metadata_protection_kind>\n"
       "          <data_protection_kind>" << v.data_protection << "</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string permissions_xml(const IdentitySpec& id, const std::string& subject, const std::string& not_before,
                            const std::string& not_after) {
  auto topics = [](const std::vector<std::string>& ts) {
    std::string o = "          <topics>\n";
    for (const auto& t : ts) o += "            <topic>" + xml_escape(t) + "</topic>\n";
    return o + "          </topics>\n";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\"" << xml_escape(id.name) << "\">\n"
       "      <subject_name>" << xml_escape(subject) << "</subject_name>\n"
       "      <validity><not_before>" << not_before << "</not_before><not_after>" << not_after << "</not_after></validity>\n";
  auto partitions = [](const std::vector<std::string>& ps) {
    std::string o = "          <partitions>\n";
    for (const auto& p : ps) o += "            <partition>" + xml_escape(p) + "</partition>\n";
    return o + "          </partitions>\n";
  };
  for (const auto& r : id.partition_rules) {  // first: see IdentitySpec::PartitionRule
    x << "      <allow_rule>\n"
         "        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n";
    if (!r.publish.empty())
      x << "        <publish>\n" << topics({r.topic}) << partitions(r.publish) << "        </publish>\n";
    if (!r.subscribe.empty())
      x << "        <subscribe>\n" << topics({r.topic}) << partitions(r.subscribe) << "        </subscribe>\n";
    x << "      </allow_rule>\n";
  }
  x << "      <allow_rule>\n"
       "        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n";
  // An empty <publish> would be a schema error: an identity that writes nothing has none.
  if (!id.publish.empty()) x << "        <publish>\n" << topics(id.publish) << "        </publish>\n";
  if (!id.subscribe.empty()) x << "        <subscribe>\n" << topics(id.subscribe) << "        </subscribe>\n";
  x << "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

std::string certificate_subject(const std::string& cert_path) { return subject_of(load_cert(cert_path).get()); }

uint8_t subject_hash_byte(const std::string& cert_path) {
  const X509Ptr cert = load_cert(cert_path);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), md, &len) != 1 || len == 0)
    throw SecurityError(cert_path + ": cannot hash the subject (" + openssl_errors() + ")");
  return md[0];
}

void create_pki(const std::string& dir_text, const PkiSpec& spec) {
  const fs::path dir = fs::absolute(dir_text);
  fs::create_directories(dir);
  const std::string days = std::to_string(spec.validity_days);
  const std::string ca_cert = (dir / "ca.cert.pem").string(), ca_key = (dir / "ca.key.pem").string();
  run_openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout", ca_key,
               "-out", ca_cert, "-days", days, "-subj", "/C=NL/O=" + spec.organisation + "/CN=" + spec.organisation + " CA"});
  const std::string not_before = iso_utc(-1), not_after = iso_utc(spec.validity_days);
  auto sign = [&](const fs::path& xml, const fs::path& p7s) {
    run_openssl({"smime", "-sign", "-in", xml.string(), "-text", "-out", p7s.string(), "-signer", ca_cert, "-inkey", ca_key});
  };

  nlohmann::json manifest = {{"ca", "ca.cert.pem"}, {"identities", nlohmann::json::array()},
                             {"governance", nlohmann::json::array()}};
  for (const auto& g : spec.governance) {
    const fs::path xml = dir / ("governance-" + g.name + ".xml");
    write_file(xml, governance_xml(g));
    sign(xml, dir / ("governance-" + g.name + ".p7s"));
    manifest["governance"].push_back({{"variant", g.name}, {"data", g.data_protection}, {"metadata", g.metadata_protection}});
  }

  std::set<std::string> names;
  for (const auto& id : spec.identities) {
    if (!names.insert(id.name).second) throw SecurityError("security: identity '" + id.name + "' is listed twice");
    const fs::path key = dir / (id.name + ".key.pem"), cert = dir / (id.name + ".cert.pem");
    const fs::path csr = dir / (id.name + ".csr");
    run_openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", key.string()});
    // Half the nonces land in each half of the order; 64 tries fail with probability 2^-64.
    int nonce = 0;
    for (;; ++nonce) {
      if (nonce == 64) throw SecurityError("security: no nonce put '" + id.name + "' into the " + to_string(id.half) + " half");
      std::string subj = "/C=NL/O=" + spec.organisation;
      if (id.half != HandshakeHalf::Any) subj += "/OU=n" + std::to_string(nonce);
      subj += "/CN=" + id.common_name;
      run_openssl({"req", "-new", "-key", key.string(), "-out", csr.string(), "-subj", subj});
      run_openssl({"x509", "-req", "-in", csr.string(), "-CA", ca_cert, "-CAkey", ca_key, "-CAcreateserial", "-days", days,
                   "-out", cert.string()});
      const bool lower = subject_hash_byte(cert.string()) < 0x80;
      if (id.half == HandshakeHalf::Any || lower == (id.half == HandshakeHalf::Lower)) break;
    }
    fs::remove(csr);
    const std::string subject = certificate_subject(cert.string());
    const fs::path perm = dir / (id.name + ".permissions.xml");
    write_file(perm, permissions_xml(id, subject, not_before, not_after));
    sign(perm, dir / (id.name + ".permissions.p7s"));
    manifest["identities"].push_back({{"name", id.name}, {"subject", subject}, {"handshake_half", to_string(id.half)},
                                      {"publish", expected_criteria(id, true)},
                                      {"subscribe", expected_criteria(id, false)}});
  }
  fs::remove(dir / "ca.cert.srl");
  write_file(dir / "pki.json", manifest.dump(2) + "\n");
}

IdentityFiles check_identity(const std::string& dir_text, const std::string& identity, const std::string& variant,
                             const IdentitySpec* expected) {
  const fs::path dir = fs::absolute(dir_text);
  if (!fs::is_directory(dir)) throw SecurityError(dir_text + ": no such directory; make it with `tandem security init`");
  IdentityFiles f;
  f.identity_ca = f.permissions_ca = (dir / "ca.cert.pem").string();
  f.identity_certificate = (dir / (identity + ".cert.pem")).string();
  f.private_key = (dir / (identity + ".key.pem")).string();
  f.governance = (dir / ("governance-" + variant + ".p7s")).string();
  f.permissions = (dir / (identity + ".permissions.p7s")).string();

  const X509Ptr ca = load_cert(f.identity_ca);
  const X509Ptr cert = load_cert(f.identity_certificate);
  const KeyPtr key = load_key(f.private_key);
  for (X509* c : {ca.get(), cert.get()}) {
    const std::string file = c == ca.get() ? f.identity_ca : f.identity_certificate;
    if (X509_cmp_current_time(X509_get0_notAfter(c)) <= 0)
      throw SecurityError(file + ": certificate expired on " + asn1_time_text(X509_get0_notAfter(c)));
    if (X509_cmp_current_time(X509_get0_notBefore(c)) >= 0)
      throw SecurityError(file + ": certificate not valid before " + asn1_time_text(X509_get0_notBefore(c)));
  }
  KeyPtr ca_key(X509_get_pubkey(ca.get()));
  if (X509_verify(cert.get(), ca_key.get()) != 1)
    throw SecurityError(f.identity_certificate + ": bad signature: not issued by the identity CA " + f.identity_ca);
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw SecurityError(f.private_key + ": does not belong to the certificate " + f.identity_certificate);

  verify_signed(f.governance, ca.get());
  const Grant grant = parse_grant(verify_signed(f.permissions, ca.get()), f.permissions);
  const std::string subject = subject_of(cert.get());
  if (grant.subject != subject)
    throw SecurityError(f.permissions + ": grants subject '" + grant.subject + "', but the certificate's subject is '" +
                        subject + "'");
  if (expected) {
    const std::vector<std::string> want_publish = expected_criteria(*expected, true);
    const std::vector<std::string> want_subscribe = expected_criteria(*expected, false);
    for (auto [what, have, want] : {std::tuple{"publish", &grant.publish, &want_publish},
                                    std::tuple{"subscribe", &grant.subscribe, &want_subscribe}}) {
      const std::string d = first_difference(*have, *want);
      if (!d.empty())
        throw SecurityError(f.permissions + ": does not match the deployment: its " + what + " rule " + d +
                            "; run `tandem security init` again for this deployment");
    }
  }
  return f;
}

}  // namespace tandem::security
