// The factory: vendor names, the compiled-in backends (backends.hpp) with their versions and
// capabilities, TANDEM_DDS, and make_participant. The only file that knows which backends this
// binary holds.
#include <algorithm>
#include <cstdlib>
#include <string>

#include "backends.hpp"

namespace tandem::transport {

namespace {
// DDS maps domain d to UDP ports 7400 + 250 d + ...; d = 232 is the last that stays below
// 65536 with the default port mapping of both vendors.
constexpr uint32_t kMaxDomainId = 232;

struct VendorName {
  Vendor vendor;
  const char* name;
};
constexpr VendorName kVendorNames[] = {
    {Vendor::Local, "local"}, {Vendor::FastDds, "fastdds"}, {Vendor::CycloneDds, "cyclonedds"}};

// What the factory needs of one compiled-in backend.
struct Backend {
  Vendor vendor;
  std::unique_ptr<Participant> (*make)(const ParticipantOptions&);
  std::string (*version)();
  VendorCapabilities (*capabilities)();
};

// The compiled-in backends, in the order available_vendors() lists them.
const std::vector<Backend>& backends() {
  static const std::vector<Backend> list = {
      {Vendor::Local, make_local_participant, [] { return std::string("in-process"); }, local_capabilities},
#ifdef TANDEM_HAVE_FASTDDS
      {Vendor::FastDds, make_fastdds_participant,
       [] { return std::string("Fast DDS ") + fastdds_library_version(); }, fastdds_capabilities},
#endif
#ifdef TANDEM_HAVE_CYCLONEDDS
      {Vendor::CycloneDds, make_cyclonedds_participant,
       [] { return std::string("Cyclone DDS ") + cyclonedds_library_version(); }, cyclonedds_capabilities},
#endif
  };
  return list;
}

const Backend* find_backend(Vendor v) {
  for (const Backend& b : backends())
    if (b.vendor == v) return &b;
  return nullptr;
}

std::string vendor_list() {
  std::string s;
  for (const Backend& b : backends()) s += (s.empty() ? "" : ", ") + std::string(to_string(b.vendor));
  return s;
}

const Backend& backend(Vendor v) {
  if (const Backend* b = find_backend(v)) return *b;
  throw TransportError(std::string(to_string(v)) + ": vendor not compiled into this binary (it has " + vendor_list() +
                       ")");
}
}  // namespace

std::optional<Vendor> parse_vendor(std::string_view text) {
  for (const VendorName& n : kVendorNames)
    if (text == n.name) return n.vendor;
  return std::nullopt;
}

const char* to_string(Vendor v) {
  for (const VendorName& n : kVendorNames)
    if (v == n.vendor) return n.name;
  return "unknown";
}

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> vs;
  for (const Backend& b : backends()) vs.push_back(b.vendor);
  return vs;
}

Vendor vendor_from_env(Vendor fallback) {
  const char* env = std::getenv("TANDEM_DDS");
  if (env == nullptr || *env == '\0') return fallback;
  const auto v = parse_vendor(env);
  if (!v) {
    throw TransportError(std::string("TANDEM_DDS='") + env +
                         "' names no vendor; expected one of local, fastdds, cyclonedds");
  }
  if (find_backend(*v) == nullptr) {
    throw TransportError(std::string("TANDEM_DDS='") + env + "': vendor not compiled into this binary (it has " +
                         vendor_list() + ")");
  }
  return *v;
}

std::string vendor_version(Vendor v) {
  if (const Backend* b = find_backend(v)) return b->version();
  return std::string(to_string(v)) + " (not compiled in)";
}

VendorCapabilities vendor_capabilities(Vendor v) { return backend(v).capabilities(); }

std::unique_ptr<Participant> make_participant(const ParticipantOptions& options) {
  if (options.domain_id > kMaxDomainId) {
    throw TransportError(std::string(to_string(options.vendor)) + ": domain id " + std::to_string(options.domain_id) +
                         " is out of range (0.." + std::to_string(kMaxDomainId) + ")");
  }
  if (options.vendor == Vendor::Local && options.security)
    throw TransportError("local: a secured participant was asked for, but the local transport has no network to "
                         "secure; use a DDS vendor");
  return backend(options.vendor).make(options);
}

}  // namespace tandem::transport
