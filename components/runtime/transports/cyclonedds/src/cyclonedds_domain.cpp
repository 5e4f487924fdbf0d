#include "cyclonedds_domain.hpp"

#include <map>
#include <mutex>

#include "cyclonedds_shm.hpp"
#include "cyclonedds_vendor_xml.hpp"  // generated: kVendorXml, kVendorXmlPath

namespace tandem::transport::cyclonedds {

namespace {

// Addresses go into XML attributes: accept host addresses and interface names only.
void check_address(const std::string& what, const std::string& a) {
  bool ok = !a.empty() && a.size() <= 253;
  for (char c : a)
    ok = ok && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '.' || c == ':' ||
                c == '-' || c == '_');
  if (!ok) throw TransportError("cyclonedds: NetworkConfig " + what + " '" + a + "' is not a host address or interface name");
}

struct DomainEntry {
  dds_entity_t handle = 0;
  std::string config;
  int refs = 0;
};

std::mutex& table_mutex() {
  static std::mutex m;
  return m;
}
std::map<uint32_t, DomainEntry>& table() {
  static std::map<uint32_t, DomainEntry> t;
  return t;
}

}  // namespace

const std::string& vendor_config_xml() {
  static const std::string xml = [] {
    std::string s = kVendorXml;
    // The network is NetworkConfig's business alone (pinning); the vendor file must not touch it.
    for (const char* forbidden : {"<General", "<Discovery", "<Interfaces", "<NetworkInterface", "<Peers", "<Partitioning"}) {
      if (s.find(forbidden) != std::string::npos)
        throw TransportError(std::string("cyclonedds: ") + kVendorXmlPath + " must not configure the network (found " +
                             forbidden + "); interfaces and peers come from NetworkConfig");
    }
    if (s.find("<SharedMemory") != std::string::npos)
      throw TransportError(std::string("cyclonedds: ") + kVendorXmlPath +
                           " must not configure SharedMemory; qos/vendor/cyclonedds.json and the run decide it");
    return s;
  }();
  return xml;
}

std::string network_config_xml(const NetworkConfig& net) {
  check_address("interface_address", net.interface_address);
  for (const std::string& p : net.peers) check_address("peer", p);
  // Linux lo has no IFF_MULTICAST flag, so Cyclone disables multicast there by itself and a
  // participant pinned to 127.0.0.1 never hears Fast DDS's multicast SPDP (discovery then waits
  // for Cyclone's own unicast SPDP, repeated only every few seconds). multicast="true" makes it
  // use multicast on the pinned interface regardless (dds-runtime.md A.2.2, fix A).
  const char* mc = net.multicast_on_interface ? "true" : "false";
  std::string x = "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General><Interfaces>";
  x += "<NetworkInterface address=\"" + net.interface_address + "\" multicast=\"" + mc + "\"/>";
  // Multicast (when allowed) carries participant discovery only; endpoints and data go unicast:
  // Fast DDS 2.9.1 peers fail an assertion in their statistics traffic manager
  // (OutputTrafficManager.hpp:87) when a Cyclone participant advertises multicast data locators.
  const char* allow = net.multicast_on_interface ? "spdp" : "false";
  x += "</Interfaces><AllowMulticast>" + std::string(allow) + "</AllowMulticast></General>";
  x += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
       std::to_string(kMaxAutoParticipantIndex) + "</MaxAutoParticipantIndex>";
  if (!net.peers.empty()) {
    x += "<Peers>";
    for (const std::string& p : net.peers) x += "<Peer address=\"" + p + "\"/>";
    x += "</Peers>";
  }
  x += "</Discovery></Domain></CycloneDDS>";
  return x;
}

std::string domain_config(const NetworkConfig& net, bool batch_writes, bool shared_memory, uint32_t domain_id) {
  std::string c = network_config_xml(net) + "," + vendor_config_xml();
  if (shared_memory) c += "," + shared_memory_config_xml(domain_id);
  if (batch_writes)
    c += ",<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Internal><WriteBatch>true</WriteBatch>"
         "</Internal></Domain></CycloneDDS>";
  return c;
}

DomainLease::DomainLease(uint32_t id, const NetworkConfig& net, bool batch_writes, bool secured)
    : id_(id), config_(domain_config(net, batch_writes, uses_shared_memory(net, secured), id)) {
  std::lock_guard<std::mutex> lock(table_mutex());
  auto it = table().find(id);
  if (it != table().end()) {
    if (it->second.config != config_)
      throw TransportError("cyclonedds: domain " + std::to_string(id) +
                           " already exists in this process with a different network configuration, write "
                           "batching or shared memory (iceoryx is off for secured participants); one process can "
                           "hold only one configuration per Cyclone domain");
    ++it->second.refs;
    return;
  }
  const dds_entity_t handle = dds_create_domain(static_cast<dds_domainid_t>(id), config_.c_str());
  if (handle == DDS_RETCODE_PRECONDITION_NOT_MET)
    throw TransportError("cyclonedds: domain " + std::to_string(id) +
                         " was already created in this process outside the tandem backend (e.g. by a bare "
                         "dds_create_participant, which reads CYCLONEDDS_URI); refusing to share it");
  if (handle < 0)
    throw TransportError("cyclonedds: dds_create_domain(" + std::to_string(id) + ") failed: " + dds_strretcode(handle) +
                         " (network configuration from NetworkConfig, knobs from " + kVendorXmlPath + ")");
  table()[id] = DomainEntry{handle, config_, 1};
}

DomainLease::~DomainLease() {
  std::lock_guard<std::mutex> lock(table_mutex());
  auto it = table().find(id_);
  if (it == table().end()) return;
  if (--it->second.refs == 0) {
    dds_delete(it->second.handle);
    table().erase(it);
  }
}

}  // namespace tandem::transport::cyclonedds
