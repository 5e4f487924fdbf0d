// The Fast DDS 2.9 backend of the transport API (make_fastdds_participant): the process set-up,
// participants, their publishers, subscribers and topics. The writers and readers are
// fastdds_endpoints.cpp; their samples are fastddsgen classes, converted by the generated
// registry (tandem_fastdds_registry.hpp).
//
// Pinning (dds-runtime.md "Network hygiene", A.2.3): before the DomainParticipantFactory is first
// used, stray configuration is removed from the environment; every participant has the builtin
// transports off and one UDPv4 transport whitelisted to NetworkConfig::interface_address, with
// unicast initial peers from NetworkConfig::peers and SPDP multicast on that interface only.
// With NetworkConfig::same_host_shared_memory (and knob shared_memory), Fast DDS's SHM transport
// sits beside it for user data between participants of this machine, and the process's own
// endpoints are delivered in-process (knob intraprocess_delivery); SHM never leaves the machine.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastrtps/config.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "backends.hpp"
#include "fastdds_endpoints.hpp"
#include "fastdds_internal.hpp"
#include "fastdds_qos.hpp"
#include "fastdds_security.hpp"
#include "thread_id_cache.hpp"
#include "tandem_fastdds_knobs.hpp"
#include "tandem_fastdds_registry.hpp"
#include "tandem/ros2/ros2_types.hpp"
#include "tandem/transport/net_address.hpp"

namespace tandem::transport {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using fastdds_gen::kFastKnobs;
using fastdds_gen::TypeEntry;

namespace fastdds_detail {

namespace {

// Fast DDS maps domain d to ports 7400 + 250 d + ...; above 232 they leave the 16-bit range.
constexpr uint32_t kMaxDomainId = 232;

eprosima::fastrtps::rtps::Locator_t udp_locator(const std::string& address, uint32_t port) {
  eprosima::fastrtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, address);
  loc.port = port;
  return loc;
}

// Fast DDS's intraprocess delivery is a library setting: one value for the whole process.
void set_intraprocess_delivery(fastdds_gen::Intraprocess mode) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  switch (mode) {
    case fastdds_gen::Intraprocess::Off: settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF; break;
    case fastdds_gen::Intraprocess::UserDataOnly:
      settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_USER_DATA_ONLY;
      break;
    case fastdds_gen::Intraprocess::Full: settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_FULL; break;
  }
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

// Fast DDS's shared memory in /dev/shm: per participant a segment "fastrtps_<uuid>" with a lock
// file "fastrtps_<uuid>_el" that its owner holds flock()ed while it lives, and per listening port
// "fastrtps_port<N>" with its own lock and mutex. A process that ends normally removes its files;
// one that is killed leaves them. Fast DDS 2.9.1 reclaims a dead port itself when a participant
// opens that port again (SharedMemGlobal::Port::is_zombie), but never a dead segment (each is up
// to knob shm_segment_bytes of memory). So every process removes, once, the segments whose lock
// no process holds (the test of Fast DDS's own `fastdds shm clean`, not packaged in Debian): a
// live participant holds its lock, so its segment stays. Names hold a fresh UUID, so no other
// process can be creating a removed name meanwhile.
void remove_dead_shared_memory() {
  namespace fs = std::filesystem;
  const fs::path dir = "/dev/shm";
  std::error_code ec;
  std::vector<std::string> locks;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind("fastrtps_", 0) == 0 && n.rfind("fastrtps_port", 0) != 0 && n.size() > 12 &&
        n.compare(n.size() - 3, 3, "_el") == 0)
      locks.push_back(n);
  }
  for (const std::string& lock : locks) {
    const fs::path lock_path = dir / lock;
    const int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {  // no owner alive
      fs::remove(dir / lock.substr(0, lock.size() - 3), ec);
      fs::remove(lock_path, ec);
    }
    ::close(fd);
  }
}

}  // namespace

void init_fastdds_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No stray vendor configuration (dds-runtime.md B.1.2 #9, B.3.1): Fast DDS 2.9 loads
    // $FASTRTPS_DEFAULT_PROFILES_FILE even when SKIP_DEFAULT_XML_FILE=1 (that only skips
    // ./DEFAULT_FASTRTPS_PROFILES.xml; XMLProfileManager::loadDefaultXMLFile), reads
    // FASTDDS_ENVIRONMENT_FILE, turns SIMPLE participants into discovery-server clients when
    // ROS_DISCOVERY_SERVER is set, and enables statistics writers from FASTDDS_STATISTICS.
    ::setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
    for (const char* var : {"FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_ENVIRONMENT_FILE", "ROS_DISCOVERY_SERVER",
                            "ROS_SUPER_CLIENT", "FASTDDS_STATISTICS"})
      ::unsetenv(var);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // Fast DDS reads its XML lazily; with the environment cleaned this loads nothing and marks
    // the profiles as loaded, so no later call can pick a file up.
    factory->load_profiles();
    remove_dead_shared_memory();
    // Links the gettid cache into every executable that uses this backend (thread_id_cache.hpp).
    (void)gettid_cache_active();
    dds::Log::SetVerbosity(dds::Log::Error);
    // Fast DDS's default consumer prints its errors on stdout, where they would interleave with
    // what a tool prints for its caller (a probe's RESULT line split by a security error in
    // mid-line). Errors and warnings go to stderr.
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<dds::StdoutErrConsumer>());
  });
}

namespace {

// The network options Fast DDS would accept but that leave the participant unpinned or
// undiscoverable.
void check_network(const ParticipantOptions& o) {
  const NetworkConfig& net = o.network;
  if (o.domain_id > kMaxDomainId)
    throw TransportError("fastdds: domain id " + std::to_string(o.domain_id) + " is out of range 0.." +
                         std::to_string(kMaxDomainId) + " (RTPS port mapping)");
  if (!is_ipv4_literal(net.interface_address))
    throw TransportError("fastdds: NetworkConfig.interface_address '" + net.interface_address +
                         "' is not an IPv4 address (the participant must be pinned to one interface)");
  if (net.interface_address == "0.0.0.0")
    throw TransportError("fastdds: NetworkConfig.interface_address 0.0.0.0 would not pin the participant");
  // Fast DDS replaces a whitelist that matches no local address by 192.0.2.0 and carries on
  // with a dead transport; say so instead.
  if (!is_local_ipv4(net.interface_address))
    throw TransportError("fastdds: NetworkConfig.interface_address " + net.interface_address +
                         " is not an address of this host");
  for (const std::string& peer : net.peers)
    if (!is_ipv4_literal(peer))
      throw TransportError("fastdds: NetworkConfig.peers entry '" + peer + "' is not an IPv4 address");
  if (net.peers.empty() && !net.multicast_on_interface)
    throw TransportError("fastdds: NetworkConfig has neither peers nor multicast: no participant could be discovered");
}

// Participant discovery pinned to the interface: SPDP by unicast to the peers, and by multicast
// on that interface only when allowed.
void pin_discovery(dds::DomainParticipantQos& pq, const ParticipantOptions& o) {
  const NetworkConfig& net = o.network;
  auto& builtin = pq.wire_protocol().builtin;
  pq.wire_protocol().participant_id = -1;  // the first free port pair, see the README
  builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
  builtin.discovery_config.use_SIMPLE_EndpointDiscoveryProtocol = true;
  builtin.discovery_config.leaseDuration =
      to_duration(kFastKnobs.participant_lease_ns, "knob participant_lease_ns");
  builtin.discovery_config.leaseDuration_announcementperiod =
      to_duration(kFastKnobs.participant_announcement_period_ns, "knob participant_announcement_period_ns");
  builtin.use_WriterLivelinessProtocol = true;
  // Secured, SPDP goes by unicast alone when there are unicast peers: with both, each
  // announcement reaches a participant twice, on its multicast and on its unicast receive
  // thread, and when many participants authenticate each other at once (one process per
  // component) Fast DDS 2.9.1 can leave endpoint pairs half matched for good: the reader reports
  // the writer matched, the writer's samples never arrive (docs/known-limitations.md).
  const bool spdp_multicast = net.multicast_on_interface && !(o.security && !net.peers.empty());
  // Metatraffic: unicast on the pinned interface, and SPDP multicast (239.255.0.1) joined and
  // sent on that interface only. Port 0 = Fast's well-known port for the participant id.
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(net.interface_address, 0));
  builtin.metatrafficMulticastLocatorList.clear();
  if (spdp_multicast) builtin.metatrafficMulticastLocatorList.push_back(udp_locator("239.255.0.1", 0));
  // Initial peers: each address without a port expands to the discovery ports of participant
  // ids 0..initial_peer_participant_ids-1 (maxInitialPeersRange below).
  builtin.initialPeersList.clear();
  for (const std::string& peer : net.peers) builtin.initialPeersList.push_back(udp_locator(peer, 0));
  // Setting peers replaces Fast's default initial peer (the SPDP multicast group), so the group
  // is listed again, with its explicit port (a port-less entry would be expanded as unicast).
  if (spdp_multicast)
    builtin.initialPeersList.push_back(
        udp_locator("239.255.0.1", pq.wire_protocol().port.getMulticastPort(o.domain_id)));
}

// Same-host shared memory for this participant: the participant's network allows it and the knob
// has it on.
bool uses_shared_memory(const NetworkConfig& net) { return net.same_host_shared_memory && kFastKnobs.shared_memory; }

// User data: UDPv4 whitelisted to the pinned interface, and beside it, where allowed, SHM.
void pin_transport(dds::DomainParticipantQos& pq, const NetworkConfig& net) {
  pq.wire_protocol().default_unicast_locator_list.clear();
  pq.wire_protocol().default_multicast_locator_list.clear();
  const bool shm = uses_shared_memory(net);
  // User data: unicast on the pinned interface. With SHM the list stays empty, so that Fast DDS
  // makes the default locator of each transport: the SHM one (its address holds this host's id,
  // which only Fast DDS computes) and the UDPv4 one, which it expands to the whitelisted
  // interface (UDPv4Transport::NormalizeLocator). Metatraffic stays on UDP (pin_discovery).
  if (!shm) pq.wire_protocol().default_unicast_locator_list.push_back(udp_locator(net.interface_address, 0));

  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {net.interface_address};
  udp->maxInitialPeersRange = kFastKnobs.initial_peer_participant_ids;
  udp->sendBufferSize = kFastKnobs.udp_send_buffer_bytes;
  udp->receiveBufferSize = kFastKnobs.udp_receive_buffer_bytes;
  pq.transport().use_builtin_transports = false;  // no unpinned default UDPv4, no default SHM
  pq.transport().user_transports.clear();
  pq.transport().user_transports.push_back(udp);
  if (shm) {
    auto mem = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    mem->segment_size(kFastKnobs.shm_segment_bytes);
    mem->port_queue_capacity(kFastKnobs.shm_port_queue_messages);
    pq.transport().user_transports.push_back(mem);
  }
}

// Compiled-in defaults, then everything that matters explicitly.
dds::DomainParticipantQos participant_qos_for(const ParticipantOptions& o) {
  dds::DomainParticipantQos pq;
  pq.name(o.name);
  pin_discovery(pq, o);
  pin_transport(pq, o.network);
  if (o.security) fastdds_detail::add_security_properties(pq, *o.security);
  return pq;
}

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const ParticipantOptions& o) : domain_(o.domain_id), secured_(o.security.has_value()) {
    check_network(o);
    init_fastdds_once();
    const dds::DomainParticipantQos pq = participant_qos_for(o);
    if (o.security) {
      // Secured, the process's own endpoints talk in-process (knob secured_intraprocess_delivery,
      // qos/vendor/fastdds.json: Fast DDS 2.9.1's receive path is too costly for a one-process
      // run's own traffic). Library-wide, and read when endpoints match, so it is set before
      // the first secured participant exists; tandem's processes are all secured or not at all.
      set_intraprocess_delivery(kFastKnobs.secured_intraprocess_delivery);
    } else {
      // Same-host paths on: the process's own endpoints in-process too (knob
      // intraprocess_delivery); off: everything through the transports. Library-wide like the
      // above; a tandem process's participants all have the same network.
      set_intraprocess_delivery(o.network.same_host_shared_memory ? kFastKnobs.intraprocess_delivery
                                                                  : fastdds_gen::Intraprocess::Off);
    }
    const NetworkConfig& net = o.network;
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(o.domain_id, pq, nullptr,
                                                                                    dds::StatusMask::none());
    if (participant_ == nullptr)
      throw TransportError("fastdds: create_participant failed on domain " + std::to_string(o.domain_id) +
                           " (interface " + net.interface_address + ")" +
                           (o.security ? "; the security plugins refused the identity " + o.security->identity_certificate +
                                             " or its governance/permissions (Fast DDS logs why)"
                                       : std::string()));
    try {
      publisher_for({});
      subscriber_for({});
    } catch (const TransportError&) {
      cleanup();
      throw;
    }
  }
  ~FastParticipant() override { cleanup(); }

  Vendor vendor() const override { return Vendor::FastDds; }
  uint32_t domain_id() const override { return domain_; }
  Notifier& notifier() override { return notifier_; }
  dds::DomainParticipant* entity() { return participant_; }

  std::unique_ptr<ErasedWriter> create_writer_erased(const TopicSpec& topic, const TypeOps&,
                                                     const QosProfile& qos) override {
    return create_endpoint<FastWriter>(
        topic, qos, "create_datawriter", [&](const QosContext& ctx) { return to_writer_qos(qos, ctx); },
        [&] { return publisher_for(qos.partitions); },
        [](dds::Publisher* g, dds::Topic* t, const dds::DataWriterQos& q, FastWriter& w) {
          return g->create_datawriter(t, q, w.listener(), dds::StatusMask::all());
        });
  }

  std::unique_ptr<ErasedReader> create_reader_erased(const TopicSpec& topic, const TypeOps&,
                                                     const QosProfile& qos) override {
    return create_endpoint<FastReader>(
        topic, qos, "create_datareader", [&](const QosContext& ctx) { return to_reader_qos(qos, ctx); },
        [&] { return subscriber_for(qos.partitions); },
        [](dds::Subscriber* g, dds::Topic* t, const dds::DataReaderQos& q, FastReader& r) {
          return g->create_datareader(t, q, r.listener(), dds::StatusMask::all());
        });
  }

 private:
  // A writer's or reader's steps, under the participant's lock: its topic, its vendor QoS, the
  // publisher or subscriber of its partitions, the endpoint object (whose listener the vendor
  // entity gets at creation), then the vendor entity.
  template <class Endpoint, class ToQos, class GroupFor, class Create>
  std::unique_ptr<Endpoint> create_endpoint(const TopicSpec& topic, const QosProfile& qos, const char* call,
                                            const ToQos& to_qos, const GroupFor& group_for, const Create& create) {
    std::lock_guard<std::mutex> lock(mutex_);
    const TypeEntry* entry = nullptr;
    dds::Topic* t = topic_for(topic, entry);
    const QosContext ctx{topic.name, topic.type_name, max_size_[entry->wire_name]};
    const auto vendor_qos = to_qos(ctx);
    auto* group = group_for();
    auto e = std::make_unique<Endpoint>(life_, group, entry, topic.name, qos.name, notifier_);
    auto* entity = create(group, t, vendor_qos, *e);
    if (entity == nullptr)
      throw TransportError(std::string("fastdds: ") + call + " failed for topic '" + topic.name +
                           "' with QoS profile '" + qos.name + "' (Fast DDS refused the QoS or the type" +
                           refusal_hint() + ")");
    e->attach(entity);
    return e;
  }

  std::string refusal_hint() const {
    return secured_ ? ", or this identity's permissions do not allow it" : "";
  }

  // PARTITION is a publisher/subscriber policy: one publisher and one subscriber per partition
  // list, made on first use and kept for the participant's life (the default partition's at once).
  dds::Publisher* publisher_for(const std::vector<std::string>& partitions) {
    return group_for<dds::PublisherQos>(publishers_, partitions, "publisher", [&](const dds::PublisherQos& q) {
      return participant_->create_publisher(q, nullptr, dds::StatusMask::none());
    });
  }
  dds::Subscriber* subscriber_for(const std::vector<std::string>& partitions) {
    return group_for<dds::SubscriberQos>(subscribers_, partitions, "subscriber", [&](const dds::SubscriberQos& q) {
      return participant_->create_subscriber(q, nullptr, dds::StatusMask::none());
    });
  }
  template <class GroupQos, class Group, class Create>
  Group* group_for(std::map<std::vector<std::string>, Group*>& groups, const std::vector<std::string>& partitions,
                   const char* what, const Create& create) {
    auto it = groups.find(partitions);
    if (it != groups.end()) return it->second;
    GroupQos q;
    for (const std::string& name : partitions) q.partition().push_back(name.c_str());
    Group* g = create(q);
    if (g == nullptr)
      throw TransportError(std::string("fastdds: creating a ") + what + " (partitions " + partition_list(partitions) +
                           ") failed on domain " + std::to_string(domain_));
    return groups.emplace(partitions, g).first->second;
  }
  static std::string partition_list(const std::vector<std::string>& partitions) {
    std::string s = "[";
    for (const std::string& n : partitions) s += (s.size() > 1 ? ", '" : "'") + n + "'";
    return s + "]";
  }

  // One Topic per name per participant, reused by every writer and reader on it. A foreign type
  // name (TopicSpec::foreign_type_name) registers the same fastddsgen type under that name,
  // keyless (m_isGetKeyDefined off: the endpoints are NO_KEY, as a ROS 2 reader's are).
  dds::Topic* topic_for(const TopicSpec& spec, const TypeEntry*& entry) {
    entry = fastdds_gen::find_type(spec.type_name);
    if (entry == nullptr)
      throw TransportError("fastdds: topic '" + spec.name + "': type '" + spec.type_name +
                           "' is not a topic type of idl/tandem_msgs.idl");
    const std::string& wire = spec.wire_type_name();
    if (!spec.foreign_type_name.empty() && !ros2::is_foreign_name_of(wire, spec.type_name))
      throw TransportError("fastdds: topic '" + spec.name + "': '" + wire + "' is no foreign name of type '" +
                           spec.type_name + "' (tandem/ros2/ros2_types.hpp)");
    auto it = topics_.find(spec.name);
    if (it != topics_.end()) {
      if (it->second->get_type_name() != wire)
        throw TransportError("fastdds: topic '" + spec.name + "' already exists with type '" +
                             it->second->get_type_name() + "', not '" + wire + "'");
      return it->second;
    }
    if (registered_.count(wire) == 0) {
      dds::TypeSupport ts(entry->make_type());
      max_size_[entry->wire_name] = ts->m_typeSize;
      if (!spec.foreign_type_name.empty()) {
        ts->setName(wire.c_str());
        ts->m_isGetKeyDefined = false;
      }
      const ReturnCode_t rc = ts.register_type(participant_, wire);
      if (rc != ReturnCode_t::RETCODE_OK)
        throw TransportError(std::string("fastdds: registering type '") + wire + "' failed: " + rc_name(rc));
      registered_.insert(wire);
    }
    dds::Topic* t = participant_->create_topic(spec.name, wire, dds::TopicQos(), nullptr, dds::StatusMask::none());
    if (t == nullptr) throw TransportError("fastdds: create_topic failed for '" + spec.name + "'");
    topics_.emplace(spec.name, t);
    return t;
  }

  void cleanup() {
    if (participant_ == nullptr) return;
    std::lock_guard<std::mutex> lock(life_->mutex);
    life_->participant_alive = false;
    // Writers and readers must be gone already (API contract); delete_contained_entities is
    // the safety net so the participant can always be deleted.
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  uint32_t domain_;
  bool secured_;  // DDS Security: a refused entity may be one the permissions do not allow
  Notifier notifier_;
  std::shared_ptr<Lifeline> life_ = std::make_shared<Lifeline>();
  std::mutex mutex_;
  dds::DomainParticipant* participant_ = nullptr;
  std::map<std::vector<std::string>, dds::Publisher*> publishers_;
  std::map<std::vector<std::string>, dds::Subscriber*> subscribers_;
  std::map<std::string, dds::Topic*> topics_;
  std::set<std::string> registered_;
  std::map<std::string, uint64_t> max_size_;
};

}  // namespace

dds::DomainParticipantQos participant_qos(Participant& participant) {
  auto* p = dynamic_cast<FastParticipant*>(&participant);
  if (p == nullptr) throw TransportError("fastdds: participant_qos: not a Fast DDS participant");
  return p->entity()->get_qos();
}

dds::DataWriterQos writer_qos(ErasedWriter& writer) {
  auto* w = dynamic_cast<FastWriter*>(&writer);
  if (w == nullptr) throw TransportError("fastdds: writer_qos: not a Fast DDS writer");
  return w->entity()->get_qos();
}

dds::DataReaderQos reader_qos(ErasedReader& reader) {
  auto* r = dynamic_cast<FastReader*>(&reader);
  if (r == nullptr) throw TransportError("fastdds: reader_qos: not a Fast DDS reader");
  return r->entity()->get_qos();
}

}  // namespace fastdds_detail

std::unique_ptr<Participant> make_fastdds_participant(const ParticipantOptions& options) {
  return std::make_unique<fastdds_detail::FastParticipant>(options);
}

const char* fastdds_library_version() { return FASTRTPS_VERSION_STR; }

}  // namespace tandem::transport
