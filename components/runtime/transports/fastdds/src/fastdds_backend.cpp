// The Fast DDS 2.9 backend of the transport API (make_fastdds_participant).
//
// Consumes ParticipantOptions / TopicSpec / QosProfile and the project's message structs;
// produces Fast DDS participants, topics, writers and readers whose samples are fastddsgen
// classes (converted by the generated registry, tandem_fastdds_registry.hpp).
//
// Pinning (dds-runtime.md "Network hygiene", A.2.3): before the DomainParticipantFactory is first
// used, stray configuration is removed from the environment; every participant has the builtin
// transports off and one UDPv4 transport whitelisted to NetworkConfig::interface_address, with
// unicast initial peers from NetworkConfig::peers and SPDP multicast on that interface only.
// No shared-memory transport: see the design notes in transports/fastdds/README.md.
#include <atomic>
#include <cstdlib>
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
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "backends.hpp"
#include "fastdds_internal.hpp"
#include "fastdds_qos.hpp"
#include "fastdds_security.hpp"
#include "raw_capture.hpp"
#include "tandem_fastdds_knobs.hpp"
#include "tandem_fastdds_registry.hpp"
#include "tandem/transport/net_address.hpp"

namespace tandem::transport {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using fastdds_gen::kFastKnobs;
using fastdds_gen::TypeEntry;

namespace fastdds_detail {

namespace {

const char* rc_name(const ReturnCode_t& rc) {
  switch (rc()) {
    case ReturnCode_t::RETCODE_OK: return "OK";
    case ReturnCode_t::RETCODE_ERROR: return "ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED: return "UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER: return "BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET: return "PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES: return "OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED: return "NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY: return "IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY: return "INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED: return "ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT: return "TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA: return "NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION: return "ILLEGAL_OPERATION";
    case ReturnCode_t::RETCODE_NOT_ALLOWED_BY_SECURITY: return "NOT_ALLOWED_BY_SECURITY";
  }
  return "unknown return code";
}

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
    set_intraprocess_delivery(kFastKnobs.intraprocess_delivery);
    dds::Log::SetVerbosity(dds::Log::Error);
    // Fast DDS's default consumer prints its errors on stdout, where they interleave with what
    // a tool prints for its caller (a probe's RESULT line was split by a security error in
    // mid-line, and the test waiting for it timed out). Errors and warnings go to stderr.
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<dds::StdoutErrConsumer>());
  });
}

namespace {

class FastParticipant;

// Shared by a participant and the writers/readers it made. The API requires entities to be
// destroyed before their participant; if one outlives it anyway, the participant has already
// deleted the vendor entity (delete_contained_entities), and the survivor must not touch it.
struct Lifeline {
  std::mutex mutex;
  bool participant_alive = true;
};

// Listeners only count statuses and signal the participant's Notifier (transport contract).
// Fast DDS hands each status to the listener by consuming its *_change fields, so the backend
// never calls get_*_status for them and reads the counts kept here instead.
class ReaderListener final : public dds::DataReaderListener {
 public:
  explicit ReaderListener(Notifier& n) : notifier_(n) {}
  void on_data_available(dds::DataReader*) override { notifier_.notify(); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched.store(s.current_count);
    notifier_.notify();
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
    alive.store(s.alive_count);
    if (s.not_alive_count_change > 0) not_alive_total.fetch_add(s.not_alive_count_change);
    notifier_.notify();
  }
  void on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus& s) override {
    deadline_total.store(s.total_count);
    notifier_.notify();
  }
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& s) override {
    incompatible_total.store(static_cast<int32_t>(s.total_count));
    notifier_.notify();
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    lost_total.store(s.total_count);
    notifier_.notify();
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& s) override {
    rejected_total.store(static_cast<int32_t>(s.total_count));
    notifier_.notify();
  }

  std::atomic<int32_t> matched{0}, alive{0}, not_alive_total{0}, deadline_total{0}, incompatible_total{0},
      lost_total{0}, rejected_total{0};

 private:
  Notifier& notifier_;
};

class WriterListener final : public dds::DataWriterListener {
 public:
  explicit WriterListener(Notifier& n) : notifier_(n) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched.store(s.current_count);
    notifier_.notify();
  }
  void on_offered_deadline_missed(dds::DataWriter*, const dds::OfferedDeadlineMissedStatus& s) override {
    deadline_total.store(s.total_count);
    notifier_.notify();
  }
  void on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& s) override {
    incompatible_total.store(static_cast<int32_t>(s.total_count));
    notifier_.notify();
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    liveliness_lost_total.store(s.total_count);
    notifier_.notify();
  }

  std::atomic<int32_t> matched{0}, deadline_total{0}, incompatible_total{0}, liveliness_lost_total{0};

 private:
  Notifier& notifier_;
};

class FastWriter final : public ErasedWriter {
 public:
  FastWriter(std::shared_ptr<Lifeline> life, dds::Publisher* publisher, const TypeEntry* entry, std::string topic,
             std::string profile, Notifier& n)
      : life_(std::move(life)), publisher_(publisher), entry_(entry), topic_(std::move(topic)),
        profile_(std::move(profile)), listener_(n), fast_sample_(entry->new_fast()) {}
  ~FastWriter() override {
    {
      std::lock_guard<std::mutex> lock(life_->mutex);
      if (writer_ != nullptr && life_->participant_alive) {
        writer_->set_listener(nullptr);
        publisher_->delete_datawriter(writer_);
      }
    }
    entry_->delete_fast(fast_sample_);
  }
  void attach(dds::DataWriter* w) { writer_ = w; }
  WriterListener* listener() { return &listener_; }
  dds::DataWriter* entity() { return writer_; }

  void write(const void* sample) override {
    const std::string err = entry_->check_project(sample);
    if (!err.empty())
      throw TransportError("fastdds: topic '" + topic_ + "' (" + entry_->wire_name + "): sample not written: " + err);
    std::lock_guard<std::mutex> lock(mutex_);
    entry_->to_fast(sample, fast_sample_);
    const ReturnCode_t rc = writer_->write(fast_sample_, dds::HANDLE_NIL);
    if (rc != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds: topic '" + topic_ + "' (" + entry_->wire_name + "): DataWriter::write failed: " +
                           rc_name(rc));
  }
  WriterStatus status() override {
    WriterStatus s;
    s.matched_readers = listener_.matched.load();
    s.incompatible_qos_total = listener_.incompatible_total.load();
    s.deadline_missed_total = listener_.deadline_total.load();
    s.liveliness_lost_total = listener_.liveliness_lost_total.load();
    return s;
  }
  QosProfile qos_readback() override {
    QosProfile p = from_writer_qos(writer_->get_qos(), profile_);
    p.partitions = publisher_->get_qos().partition().names();  // a publisher policy
    return p;
  }
  void assert_liveliness() override {
    if (writer_->get_qos().liveliness().kind == dds::AUTOMATIC_LIVELINESS_QOS) return;  // Fast asserts it itself
    const ReturnCode_t rc = writer_->assert_liveliness();
    if (rc != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds: topic '" + topic_ + "': assert_liveliness failed: " + rc_name(rc));
  }

 private:
  std::shared_ptr<Lifeline> life_;
  dds::Publisher* publisher_;
  const TypeEntry* entry_;
  std::string topic_, profile_;
  WriterListener listener_;
  dds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  void* fast_sample_;
};

class FastReader final : public ErasedReader {
 public:
  FastReader(std::shared_ptr<Lifeline> life, dds::Subscriber* subscriber, const TypeEntry* entry, std::string topic,
             std::string profile, Notifier& n)
      : life_(std::move(life)), subscriber_(subscriber), entry_(entry), topic_(std::move(topic)),
        profile_(std::move(profile)), listener_(n), fast_sample_(entry->new_fast()),
        project_sample_(entry->new_project()) {}
  ~FastReader() override {
    {
      std::lock_guard<std::mutex> lock(life_->mutex);
      if (reader_ != nullptr && life_->participant_alive) {
        reader_->set_listener(nullptr);
        subscriber_->delete_datareader(reader_);
      }
    }
    entry_->delete_fast(fast_sample_);
    entry_->delete_project(project_sample_);
  }
  void attach(dds::DataReader* r) {
    reader_ = r;
    infinite_lease_ = r->get_qos().liveliness().lease_duration.is_infinite();
  }
  ReaderListener* listener() { return &listener_; }
  dds::DataReader* entity() { return reader_; }

  std::size_t take(const std::function<void(const void*)>& sink, std::size_t max_samples) override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t taken = 0;
    dds::SampleInfo info;
    while (taken < max_samples) {
      const ReturnCode_t rc = reader_->take_next_sample(fast_sample_, &info);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) break;
      if (rc != ReturnCode_t::RETCODE_OK)
        throw TransportError("fastdds: topic '" + topic_ + "': take_next_sample failed: " + rc_name(rc));
      if (!info.valid_data) continue;  // dispose / unregister notifications carry no sample
      entry_->from_fast(fast_sample_, project_sample_);
      // A remote writer (another vendor, a foreign tool) may put a sample on the wire that does
      // not fit the IDL; it is rejected and counted, never delivered.
      if (!entry_->check_project(project_sample_).empty()) {
        ++rejected_by_backend_;
        continue;
      }
      sink(project_sample_);
      ++taken;
    }
    return taken;
  }
  // The payload comes from the registered type's deserialize(), armed for this thread
  // (raw_capture.hpp); the timestamps from SampleInfo.
  std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t taken = 0;
    dds::SampleInfo info;
    struct Arm {
      std::vector<uint8_t>* previous;
      explicit Arm(std::vector<uint8_t>* slot) : previous(raw_capture_slot()) { raw_capture_slot() = slot; }
      ~Arm() { raw_capture_slot() = previous; }
    };
    while (taken < max_samples) {
      ReturnCode_t rc;
      {
        Arm arm(&raw_buffer_);
        raw_buffer_.clear();
        rc = reader_->take_next_sample(fast_sample_, &info);
      }
      if (rc == ReturnCode_t::RETCODE_NO_DATA) break;
      if (rc != ReturnCode_t::RETCODE_OK)
        throw TransportError("fastdds: topic '" + topic_ + "': take_next_sample failed: " + rc_name(rc));
      if (!info.valid_data) continue;
      RawSample r;
      r.data = raw_buffer_.data();
      r.size = raw_buffer_.size();
      r.source_timestamp_ns = info.source_timestamp.to_ns();
      r.reception_timestamp_ns = info.reception_timestamp.to_ns();
      ++taken;
      sink(r);
    }
    return taken;
  }

  ReaderStatus status() override {
    ReaderStatus s;
    s.matched_writers = listener_.matched.load();
    // Fast DDS tracks writer liveliness only for readers with a finite lease
    // (StatefulReader::matched_writer_add registers writers with the liveliness manager only
    // then); with an infinite requested lease it never reports a change, and every matched
    // writer counts as alive.
    s.alive_writers = infinite_lease_ ? s.matched_writers : listener_.alive.load();
    s.not_alive_writers_total = listener_.not_alive_total.load();
    s.incompatible_qos_total = listener_.incompatible_total.load();
    s.deadline_missed_total = listener_.deadline_total.load();
    s.samples_lost_total = listener_.lost_total.load();
    s.samples_rejected_total = listener_.rejected_total.load() + rejected_by_backend_.load();
    return s;
  }
  QosProfile qos_readback() override {
    QosProfile p = from_reader_qos(reader_->get_qos(), profile_);
    p.partitions = subscriber_->get_qos().partition().names();  // a subscriber policy
    return p;
  }

 private:
  std::shared_ptr<Lifeline> life_;
  dds::Subscriber* subscriber_;
  const TypeEntry* entry_;
  std::string topic_, profile_;
  ReaderListener listener_;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  void* fast_sample_;
  void* project_sample_;
  std::atomic<int32_t> rejected_by_backend_{0};
  bool infinite_lease_ = false;
  std::vector<uint8_t> raw_buffer_;
};

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const ParticipantOptions& o) : domain_(o.domain_id), secured_(o.security.has_value()) {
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

    init_fastdds_once();

    dds::DomainParticipantQos pq;  // compiled-in defaults, then everything that matters explicitly
    pq.name(o.name);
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
    // thread, and in one-process-per-component runs (8 participants, each authenticating every
    // other at once) Fast DDS 2.9.1 then left endpoint pairs half matched for good: the reader
    // reported the writer matched, the writer's samples never arrived (README, "Security").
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
    // User data: unicast on the pinned interface only.
    pq.wire_protocol().default_unicast_locator_list.clear();
    pq.wire_protocol().default_unicast_locator_list.push_back(udp_locator(net.interface_address, 0));
    pq.wire_protocol().default_multicast_locator_list.clear();

    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {net.interface_address};
    udp->maxInitialPeersRange = kFastKnobs.initial_peer_participant_ids;
    udp->sendBufferSize = kFastKnobs.udp_send_buffer_bytes;
    udp->receiveBufferSize = kFastKnobs.udp_receive_buffer_bytes;
    pq.transport().use_builtin_transports = false;  // no SHM, no unpinned default UDPv4
    pq.transport().user_transports.clear();
    pq.transport().user_transports.push_back(udp);
    if (o.security) {
      fastdds_detail::add_security_properties(pq, *o.security);
      // Secured, the process's own endpoints talk in-process (knob secured_intraprocess_delivery,
      // qos/vendor/fastdds.json: Fast DDS 2.9.1's receive path is too costly for a one-process
      // run's own traffic). Library-wide, and read when endpoints match, so it is set before
      // the first secured participant exists; tandem's processes are all secured or not at all.
      set_intraprocess_delivery(kFastKnobs.secured_intraprocess_delivery);
    }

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
    std::lock_guard<std::mutex> lock(mutex_);
    const TypeEntry* entry = nullptr;
    dds::Topic* t = topic_for(topic, entry);
    const QosContext ctx{topic.name, topic.type_name, max_size_[entry->wire_name]};
    dds::DataWriterQos wq = to_writer_qos(qos, ctx);
    dds::Publisher* publisher = publisher_for(qos.partitions);
    auto w = std::make_unique<FastWriter>(life_, publisher, entry, topic.name, qos.name, notifier_);
    dds::DataWriter* dw = publisher->create_datawriter(t, wq, w->listener(), dds::StatusMask::all());
    if (dw == nullptr)
      throw TransportError("fastdds: create_datawriter failed for topic '" + topic.name + "' with QoS profile '" +
                           qos.name + "' (Fast DDS refused the QoS or the type" + refusal_hint() + ")");
    w->attach(dw);
    return w;
  }

  std::string refusal_hint() const {
    return secured_ ? ", or this identity's permissions do not allow it" : "";
  }

  std::unique_ptr<ErasedReader> create_reader_erased(const TopicSpec& topic, const TypeOps&,
                                                     const QosProfile& qos) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const TypeEntry* entry = nullptr;
    dds::Topic* t = topic_for(topic, entry);
    const QosContext ctx{topic.name, topic.type_name, max_size_[entry->wire_name]};
    dds::DataReaderQos rq = to_reader_qos(qos, ctx);
    dds::Subscriber* subscriber = subscriber_for(qos.partitions);
    auto r = std::make_unique<FastReader>(life_, subscriber, entry, topic.name, qos.name, notifier_);
    dds::DataReader* dr = subscriber->create_datareader(t, rq, r->listener(), dds::StatusMask::all());
    if (dr == nullptr)
      throw TransportError("fastdds: create_datareader failed for topic '" + topic.name + "' with QoS profile '" +
                           qos.name + "' (Fast DDS refused the QoS or the type" + refusal_hint() + ")");
    r->attach(dr);
    return r;
  }

 private:
  // PARTITION is a publisher/subscriber policy: one publisher and one subscriber per partition
  // list, made on first use and kept for the participant's life (the default partition's at once).
  dds::Publisher* publisher_for(const std::vector<std::string>& partitions) {
    auto it = publishers_.find(partitions);
    if (it != publishers_.end()) return it->second;
    dds::PublisherQos q;
    for (const std::string& name : partitions) q.partition().push_back(name.c_str());
    dds::Publisher* p = participant_->create_publisher(q, nullptr, dds::StatusMask::none());
    if (p == nullptr)
      throw TransportError("fastdds: creating a publisher (partitions " + partition_list(partitions) +
                           ") failed on domain " + std::to_string(domain_));
    return publishers_.emplace(partitions, p).first->second;
  }
  dds::Subscriber* subscriber_for(const std::vector<std::string>& partitions) {
    auto it = subscribers_.find(partitions);
    if (it != subscribers_.end()) return it->second;
    dds::SubscriberQos q;
    for (const std::string& name : partitions) q.partition().push_back(name.c_str());
    dds::Subscriber* sub = participant_->create_subscriber(q, nullptr, dds::StatusMask::none());
    if (sub == nullptr)
      throw TransportError("fastdds: creating a subscriber (partitions " + partition_list(partitions) +
                           ") failed on domain " + std::to_string(domain_));
    return subscribers_.emplace(partitions, sub).first->second;
  }
  static std::string partition_list(const std::vector<std::string>& partitions) {
    std::string s = "[";
    for (const std::string& n : partitions) s += (s.size() > 1 ? ", '" : "'") + n + "'";
    return s + "]";
  }

  // One Topic per name per participant, reused by every writer and reader on it.
  dds::Topic* topic_for(const TopicSpec& spec, const TypeEntry*& entry) {
    entry = fastdds_gen::find_type(spec.type_name);
    if (entry == nullptr)
      throw TransportError("fastdds: topic '" + spec.name + "': type '" + spec.type_name +
                           "' is not a topic type of idl/tandem_msgs.idl");
    auto it = topics_.find(spec.name);
    if (it != topics_.end()) {
      if (it->second->get_type_name() != spec.type_name)
        throw TransportError("fastdds: topic '" + spec.name + "' already exists with type '" +
                             it->second->get_type_name() + "', not '" + spec.type_name + "'");
      return it->second;
    }
    if (registered_.count(spec.type_name) == 0) {
      dds::TypeSupport ts(entry->make_type());
      max_size_[entry->wire_name] = ts->m_typeSize;
      const ReturnCode_t rc = ts.register_type(participant_, entry->wire_name);
      if (rc != ReturnCode_t::RETCODE_OK)
        throw TransportError(std::string("fastdds: registering type '") + entry->wire_name + "' failed: " + rc_name(rc));
      registered_.insert(spec.type_name);
    }
    dds::Topic* t = participant_->create_topic(spec.name, spec.type_name, dds::TopicQos(), nullptr,
                                               dds::StatusMask::none());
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
