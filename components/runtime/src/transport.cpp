// The factory: vendor names, the compiled-in vendor list, TANDEM_DDS, and make_participant.
// The only file that knows which backends this binary holds (backends.hpp).
#include <algorithm>
#include <cstdlib>
#include <string>

#include "backends.hpp"

namespace tandem::transport {

namespace {
// DDS maps domain d to UDP ports 7400 + 250 d + ...; d = 232 is the last that stays below
// 65536 with the default port mapping of both vendors.
constexpr uint32_t kMaxDomainId = 232;

std::string vendor_list(const std::vector<Vendor>& vs) {
  std::string s;
  for (Vendor v : vs) s += (s.empty() ? "" : ", ") + std::string(to_string(v));
  return s;
}
}  // namespace

std::optional<Vendor> parse_vendor(std::string_view text) {
  if (text == "local") return Vendor::Local;
  if (text == "fastdds") return Vendor::FastDds;
  if (text == "cyclonedds") return Vendor::CycloneDds;
  return std::nullopt;
}

const char* to_string(Vendor v) {
  switch (v) {
    case Vendor::Local: return "local";
    case Vendor::FastDds: return "fastdds";
    case Vendor::CycloneDds: return "cyclonedds";
  }
  return "unknown";
}

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> vs{Vendor::Local};
#ifdef TANDEM_HAVE_FASTDDS
  vs.push_back(Vendor::FastDds);
#endif
#ifdef TANDEM_HAVE_CYCLONEDDS
  vs.push_back(Vendor::CycloneDds);
#endif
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
  const auto vs = available_vendors();
  if (std::find(vs.begin(), vs.end(), *v) == vs.end()) {
    throw TransportError(std::string("TANDEM_DDS='") + env + "': vendor not compiled into this binary (it has " +
                         vendor_list(vs) + ")");
  }
  return *v;
}

bool vendor_initiates_secure_handshakes(Vendor v) { return v == Vendor::CycloneDds; }

std::string vendor_version(Vendor v) {
  switch (v) {
    case Vendor::Local: return "in-process";
    case Vendor::FastDds:
#ifdef TANDEM_HAVE_FASTDDS
      return std::string("Fast DDS ") + fastdds_library_version();
#else
      break;
#endif
    case Vendor::CycloneDds:
#ifdef TANDEM_HAVE_CYCLONEDDS
      return std::string("Cyclone DDS ") + cyclonedds_library_version();
#else
      break;
#endif
  }
  return std::string(to_string(v)) + " (not compiled in)";
}

std::unique_ptr<Participant> make_participant(const ParticipantOptions& options) {
  if (options.domain_id > kMaxDomainId) {
    throw TransportError(std::string(to_string(options.vendor)) + ": domain id " + std::to_string(options.domain_id) +
                         " is out of range (0.." + std::to_string(kMaxDomainId) + ")");
  }
  switch (options.vendor) {
    case Vendor::Local:
      if (options.security)
        throw TransportError("local: a secured participant was asked for, but the local transport has no network to "
                             "secure; use a DDS vendor");
      return make_local_participant(options);
    case Vendor::FastDds:
#ifdef TANDEM_HAVE_FASTDDS
      return make_fastdds_participant(options);
#else
      break;
#endif
    case Vendor::CycloneDds:
#ifdef TANDEM_HAVE_CYCLONEDDS
      return make_cyclonedds_participant(options);
#else
      break;
#endif
  }
  throw TransportError(std::string(to_string(options.vendor)) + ": vendor not compiled into this binary (it has " +
                       vendor_list(available_vendors()) + ")");
}

}  // namespace tandem::transport
