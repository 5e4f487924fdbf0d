// The Cyclone DDS 0.10 backend (C API, idlc types): make_cyclonedds_participant.
//
// Consumes ParticipantOptions, TopicSpecs and QosProfiles; produces a Participant whose writers
// convert project structs to idlc C structs (generated converters, cyclonedds_types.hpp) and
// dds_write them, and whose readers dds_take loaned C samples and convert them back.
//
// - Domain: created explicitly from NetworkConfig + qos/vendor/cyclonedds.xml (loopback-pinned
//   by default; CYCLONEDDS_URI never consulted), shared by every participant of the process on
//   the same id (cyclonedds_domain.hpp).
// - Topics: one per name per participant, created on first use with no topic QoS; a second use
//   with another type is an error.
// - QoS: every field of QosProfile mapped explicitly (cyclonedds_qos.hpp); readback from
//   dds_get_qos on the created entity.
// - Listeners only record status counts and signal the participant's Notifier; data is taken on
//   the caller's thread.
// - Write batching (ParticipantOptions::batch_writes): the domain runs with Internal/WriteBatch,
//   so dds_write queues a writer's samples in its transmit pack; a writer that wrote marks itself
//   pending, and flush_writes() (the executor, once per round of steps; and the Notifier before
//   every wait) calls dds_write_flush on the pending writers. Local readers get each sample at
//   dds_write either way; only the packets to other processes are batched.
// - iceoryx (cyclonedds_shm.hpp): with NetworkConfig::same_host_shared_memory and
//   shared_memory_daemon, unsecured, the domain has SharedMemory on; Cyclone then sends the
//   samples of the endpoints whose type and QoS allow it to same-host readers through iceoryx
//   (woken by the iceoryx listener thread of the domain, which stores them in the reader's
//   history and so runs the same data-available listener), all others over UDP.
#include <atomic>
#include <cstring>
#include <vector>
#include <map>
#include <mutex>
#include <string>

#include "backends.hpp"
#include "cyclonedds_domain.hpp"
#include "cyclonedds_qos.hpp"
#include "cyclonedds_security.hpp"
#include "cyclonedds_types.hpp"
#include "dds/dds.h"
#include "dds/ddsi/ddsi_serdata.h"
#include "dds/version.h"
#include "tandem/transport/wall_clock.hpp"

namespace tandem::transport {

namespace {

using cyclonedds::CSample;
using cyclonedds::CycloneType;
using cyclonedds::DomainLease;
using cyclonedds::EntityRole;

std::string where(const TopicSpec& t) { return "cyclonedds: topic '" + t.name + "' (" + t.type_name + ")"; }

[[noreturn]] void fail_rc(const std::string& context, const char* call, dds_return_t rc) {
  throw TransportError(context + ": " + call + " failed: " + dds_strretcode(rc));
}

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

// Status counters written by Cyclone's listener threads, read by status(). Every callback also
// signals the participant's Notifier. The values are Cyclone's own absolute counts from the
// status passed to the callback; nothing here calls dds_get_*_status, so the per-event
// "_change" fields that the listener consumes are never reset behind its back.
struct WriterCounters {
  Notifier* notifier;
  std::atomic<int32_t> matched{0};
  std::atomic<int32_t> incompatible_total{0};
  std::atomic<int32_t> deadline_total{0};
  std::atomic<int32_t> liveliness_lost_total{0};
};

struct ReaderCounters {
  Notifier* notifier;
  std::atomic<int32_t> matched{0};
  std::atomic<int32_t> alive{0};
  std::atomic<int32_t> not_alive_total{0};
  std::atomic<int32_t> incompatible_total{0};
  std::atomic<int32_t> deadline_total{0};
  std::atomic<int32_t> lost_total{0};
  std::atomic<int32_t> rejected_total{0};
};

extern "C" {
static void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  auto* c = static_cast<WriterCounters*>(arg);
  c->matched.store(static_cast<int32_t>(s.current_count));
  c->notifier->notify();
}
static void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
  auto* c = static_cast<WriterCounters*>(arg);
  c->incompatible_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
static void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
  auto* c = static_cast<WriterCounters*>(arg);
  c->deadline_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
static void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
  auto* c = static_cast<WriterCounters*>(arg);
  c->liveliness_lost_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}

static void on_data_available(dds_entity_t, void* arg) { static_cast<ReaderCounters*>(arg)->notifier->notify(); }
static void on_subscription_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->matched.store(static_cast<int32_t>(s.current_count));
  c->notifier->notify();
}
static void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->alive.store(static_cast<int32_t>(s.alive_count));
  // reset_on_invoke: the change fields are this event's delta.
  if (s.not_alive_count_change > 0) c->not_alive_total.fetch_add(s.not_alive_count_change);
  c->notifier->notify();
}
static void on_requested_incompatible_qos(dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->incompatible_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
static void on_requested_deadline_missed(dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->deadline_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
static void on_sample_lost(dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->lost_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
static void on_sample_rejected(dds_entity_t, const dds_sample_rejected_status_t s, void* arg) {
  auto* c = static_cast<ReaderCounters*>(arg);
  c->rejected_total.store(static_cast<int32_t>(s.total_count));
  c->notifier->notify();
}
}  // extern "C"

// The writers of a batching participant that wrote since the last flush.
class PendingFlushes {
 public:
  void mark(dds_entity_t writer, bool& pending) {
    std::lock_guard<std::mutex> l(mutex_);
    if (pending) return;
    pending = true;
    writers_.push_back({writer, &pending});
  }
  void flush_all() {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& [w, pending] : writers_) {
      dds_write_flush(w);
      *pending = false;
    }
    writers_.clear();
  }
  /// A writer about to be deleted: its held samples go out first.
  void flush_one(dds_entity_t writer) {
    std::lock_guard<std::mutex> l(mutex_);
    for (auto it = writers_.begin(); it != writers_.end(); ++it)
      if (it->first == writer) {
        dds_write_flush(writer);
        *it->second = false;
        writers_.erase(it);
        return;
      }
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<dds_entity_t, bool*>> writers_;
};

class CycloneWriter final : public ErasedWriter {
 public:
  CycloneWriter(dds_entity_t participant, dds_entity_t topic, const TopicSpec& spec, const CycloneType& type,
                const QosProfile& profile, Notifier& notifier, PendingFlushes* pending)
      : spec_(spec), type_(type), profile_name_(profile.name), sample_(type), flushes_(pending) {
    counters_ = std::make_unique<WriterCounters>();
    counters_->notifier = &notifier;
    const cyclonedds::QosPtr qos = cyclonedds::make_dds_qos(profile, EntityRole::Writer);
    dds_qset_entity_name(qos.get(), spec.name.c_str());
    ListenerPtr l(dds_create_listener(counters_.get()));
    dds_lset_publication_matched_arg(l.get(), on_publication_matched, counters_.get(), true);
    dds_lset_offered_incompatible_qos_arg(l.get(), on_offered_incompatible_qos, counters_.get(), true);
    dds_lset_offered_deadline_missed_arg(l.get(), on_offered_deadline_missed, counters_.get(), true);
    dds_lset_liveliness_lost_arg(l.get(), on_liveliness_lost, counters_.get(), true);
    writer_ = dds_create_writer(participant, topic, qos.get(), l.get());
    if (writer_ < 0) fail_rc(where(spec) + ", QoS profile '" + profile.name + "'", "dds_create_writer", writer_);
  }
  ~CycloneWriter() override {
    if (flushes_) flushes_->flush_one(writer_);
    // dds_delete waits for running listener callbacks, so counters_ outlives them.
    dds_delete(writer_);
  }

  void write(const void* sample) override {
    try {
      sample_.assign(sample);
    } catch (const TransportError& e) {
      throw TransportError(where(spec_) + ": sample not written: " + e.what());
    }
    const dds_return_t rc = dds_write(writer_, sample_.get());
    sample_.clear();
    if (rc == DDS_RETCODE_TIMEOUT)
      throw TransportError(where(spec_) + ": dds_write timed out after max_blocking_time of QoS profile '" +
                           profile_name_ + "' (reliable history or resource limits full)");
    if (rc != DDS_RETCODE_OK) fail_rc(where(spec_), "dds_write", rc);
    if (flushes_) flushes_->mark(writer_, pending_);
  }

  WriterStatus status() override {
    WriterStatus s;
    s.matched_readers = counters_->matched.load();
    s.incompatible_qos_total = counters_->incompatible_total.load();
    s.deadline_missed_total = counters_->deadline_total.load();
    s.liveliness_lost_total = counters_->liveliness_lost_total.load();
    return s;
  }

  QosProfile qos_readback() override {
    QosProfile p = cyclonedds::readback_qos(writer_, EntityRole::Writer, profile_name_);
    p.partitions = cyclonedds::readback_partitions(dds_get_parent(writer_));  // the publisher's
    return p;
  }

  // dds_assert_liveliness renews the MANUAL_BY_TOPIC lease and sends a liveliness heartbeat.
  // Cyclone 0.10 limitation: once the lease has expired, a heartbeat only renews the lease and
  // does not make the writer alive again (q_receive.c handle_Heartbeat; the data path calls
  // proxy_writer_set_alive_may_unlock); only the writer's next write does, in-process and across
  // processes (cyclonedds_qos_test, DeadlineMissesAndLivelinessChangesAreCounted).
  void assert_liveliness() override {
    const dds_return_t rc = dds_assert_liveliness(writer_);
    if (rc != DDS_RETCODE_OK) fail_rc(where(spec_), "dds_assert_liveliness", rc);
  }

 private:
  TopicSpec spec_;
  const CycloneType& type_;
  std::string profile_name_;
  CSample sample_;
  std::unique_ptr<WriterCounters> counters_;
  dds_entity_t writer_ = 0;
  PendingFlushes* flushes_ = nullptr;  // set when the participant batches writes
  bool pending_ = false;               // guarded by flushes_'s mutex
};

class CycloneReader final : public ErasedReader {
 public:
  CycloneReader(dds_entity_t participant, dds_entity_t topic, const TopicSpec& spec, const CycloneType& type,
                const QosProfile& profile, Notifier& notifier)
      : spec_(spec), type_(type), profile_name_(profile.name), scratch_(type.new_project(), type.delete_project) {
    counters_ = std::make_unique<ReaderCounters>();
    counters_->notifier = &notifier;
    const cyclonedds::QosPtr qos = cyclonedds::make_dds_qos(profile, EntityRole::Reader);
    dds_qset_entity_name(qos.get(), spec.name.c_str());
    ListenerPtr l(dds_create_listener(counters_.get()));
    dds_lset_data_available_arg(l.get(), on_data_available, counters_.get(), true);
    dds_lset_subscription_matched_arg(l.get(), on_subscription_matched, counters_.get(), true);
    dds_lset_liveliness_changed_arg(l.get(), on_liveliness_changed, counters_.get(), true);
    dds_lset_requested_incompatible_qos_arg(l.get(), on_requested_incompatible_qos, counters_.get(), true);
    dds_lset_requested_deadline_missed_arg(l.get(), on_requested_deadline_missed, counters_.get(), true);
    dds_lset_sample_lost_arg(l.get(), on_sample_lost, counters_.get(), true);
    dds_lset_sample_rejected_arg(l.get(), on_sample_rejected, counters_.get(), true);
    reader_ = dds_create_reader(participant, topic, qos.get(), l.get());
    if (reader_ < 0) fail_rc(where(spec) + ", QoS profile '" + profile.name + "'", "dds_create_reader", reader_);
  }
  ~CycloneReader() override { dds_delete(reader_); }

  std::size_t take(const std::function<void(const void*)>& sink, std::size_t max_samples) override {
    constexpr std::size_t kBatch = 64;
    std::size_t taken = 0;
    while (taken < max_samples) {
      const std::size_t want = std::min(kBatch, max_samples - taken);
      void* samples[kBatch] = {nullptr};  // samples[0] == nullptr: Cyclone loans the buffers
      dds_sample_info_t infos[kBatch];
      const int32_t n = dds_take(reader_, samples, infos, want, static_cast<uint32_t>(want));
      if (n < 0) fail_rc(where(spec_), "dds_take", n);
      if (n == 0) break;
      struct LoanGuard {
        dds_entity_t reader;
        void** samples;
        int32_t n;
        ~LoanGuard() { dds_return_loan(reader, samples, n); }
      } guard{reader_, samples, n};
      for (int32_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;  // dispose / unregister notifications carry no data
        type_.from_c(samples[i], scratch_.get());
        ++taken;
        sink(scratch_.get());
      }
      if (static_cast<std::size_t>(n) < want) break;
    }
    return taken;
  }

  // dds_takecdr hands over Cyclone's serdata: ddsi_serdata_to_ser copies the payload with its
  // encapsulation header exactly as received (recording.md 4.6). Cyclone keeps no reception
  // time, so the clock is read here.
  std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) override {
    constexpr std::size_t kBatch = 64;
    std::size_t taken = 0;
    while (taken < max_samples) {
      const std::size_t want = std::min(kBatch, max_samples - taken);
      ddsi_serdata* serdata[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const int32_t n = dds_takecdr(reader_, serdata, static_cast<uint32_t>(want), infos, DDS_ANY_STATE);
      if (n < 0) fail_rc(where(spec_), "dds_takecdr", n);
      if (n == 0) break;
      struct Unref {
        ddsi_serdata** d;
        int32_t n;
        ~Unref() {
          for (int32_t i = 0; i < n; ++i) ddsi_serdata_unref(d[i]);
        }
      } guard{serdata, n};
      const int64_t now_ns = realtime_ns();
      for (int32_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const uint32_t size = ddsi_serdata_size(serdata[i]);
        raw_buffer_.resize(size);
        ddsi_serdata_to_ser(serdata[i], 0, size, raw_buffer_.data());
        RawSample r;
        r.data = raw_buffer_.data();
        r.size = size;
        r.source_timestamp_ns = infos[i].source_timestamp;
        r.reception_timestamp_ns = now_ns;
        ++taken;
        sink(r);
      }
      if (static_cast<std::size_t>(n) < want) break;
    }
    return taken;
  }

  ReaderStatus status() override {
    ReaderStatus s;
    s.matched_writers = counters_->matched.load();
    s.alive_writers = counters_->alive.load();
    s.not_alive_writers_total = counters_->not_alive_total.load();
    s.incompatible_qos_total = counters_->incompatible_total.load();
    s.deadline_missed_total = counters_->deadline_total.load();
    s.samples_lost_total = counters_->lost_total.load();
    s.samples_rejected_total = counters_->rejected_total.load();
    return s;
  }

  QosProfile qos_readback() override {
    QosProfile p = cyclonedds::readback_qos(reader_, EntityRole::Reader, profile_name_);
    p.partitions = cyclonedds::readback_partitions(dds_get_parent(reader_));  // the subscriber's
    return p;
  }

 private:
  TopicSpec spec_;
  const CycloneType& type_;
  std::string profile_name_;
  std::unique_ptr<void, void (*)(void*)> scratch_;
  std::unique_ptr<ReaderCounters> counters_;
  dds_entity_t reader_ = 0;
  std::vector<uint8_t> raw_buffer_;
};

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options)
      : options_(options),
        domain_(options.domain_id, options.network, options.batch_writes, options.security.has_value()) {
    if (options.batch_writes) notifier_.set_before_wait([this] { flushes_.flush_all(); });
    cyclonedds::QosPtr qos(dds_create_qos());
    dds_qset_entity_name(qos.get(), options.name.c_str());
    if (options.security) cyclonedds::set_security_properties(qos.get(), *options.security);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), qos.get(), nullptr);
    if (participant_ < 0)
      fail_rc("cyclonedds: participant '" + options.name + "' on domain " + std::to_string(options.domain_id),
              "dds_create_participant", participant_);
  }
  ~CycloneParticipant() override {
    // Deletes the topics (and any writer/reader still alive, against the documented lifetime).
    dds_delete(participant_);
  }

  Vendor vendor() const override { return Vendor::CycloneDds; }
  uint32_t domain_id() const override { return options_.domain_id; }
  Notifier& notifier() override { return notifier_; }

  std::unique_ptr<ErasedWriter> create_writer_erased(const TopicSpec& topic, const TypeOps& ops,
                                                     const QosProfile& qos) override {
    const CycloneType& type = lookup(topic, ops);
    const dds_entity_t topic_handle = topic_for(topic, type);
    return std::make_unique<CycloneWriter>(group_for(publishers_, qos.partitions, true), topic_handle, topic, type, qos,
                                           notifier_, options_.batch_writes ? &flushes_ : nullptr);
  }
  void flush_writes() override {
    if (options_.batch_writes) flushes_.flush_all();
  }
  std::unique_ptr<ErasedReader> create_reader_erased(const TopicSpec& topic, const TypeOps& ops,
                                                     const QosProfile& qos) override {
    const CycloneType& type = lookup(topic, ops);
    const dds_entity_t topic_handle = topic_for(topic, type);
    return std::make_unique<CycloneReader>(group_for(subscribers_, qos.partitions, false), topic_handle, topic, type,
                                           qos, notifier_);
  }

 private:
  static const CycloneType& lookup(const TopicSpec& topic, const TypeOps& ops) {
    if (ops.type_name != topic.type_name)
      throw TransportError(where(topic) + ": the sample type is '" + ops.type_name + "'");
    const CycloneType* type = cyclonedds::find_cyclone_type(topic.type_name);
    if (!type) throw TransportError(where(topic) + ": no Cyclone type is generated for this type name");
    return *type;
  }

  // A foreign type name (TopicSpec::foreign_type_name) takes its keyless descriptor from the
  // ROS 2 table; the samples keep the tandem type's converters (same C layout).
  dds_entity_t topic_for(const TopicSpec& spec, const CycloneType& type) {
    const dds_topic_descriptor_t* descriptor = type.descriptor;
    if (!spec.foreign_type_name.empty()) {
      const cyclonedds::ForeignCycloneType* f = cyclonedds::find_foreign_cyclone_type(spec.foreign_type_name);
      if (!f || spec.type_name != f->tandem_type)
        throw TransportError(where(spec) + ": '" + spec.foreign_type_name + "' is no foreign name of this type");
      descriptor = f->descriptor;
    }
    std::lock_guard<std::mutex> lock(topics_mutex_);
    auto it = topics_.find(spec.name);
    if (it != topics_.end()) {
      if (it->second.type_name != spec.wire_type_name())
        throw TransportError(where(spec) + ": this participant already has the topic with type '" +
                             it->second.type_name + "'");
      return it->second.handle;
    }
    const dds_entity_t t = dds_create_topic(participant_, descriptor, spec.name.c_str(), nullptr, nullptr);
    if (t == DDS_RETCODE_BAD_PARAMETER)
      throw TransportError(where(spec) + ": dds_create_topic failed: Bad Parameter (check the topic name: Cyclone "
                                         "accepts letters, digits, '_' and '/', not starting with a digit)");
    if (t < 0) fail_rc(where(spec), "dds_create_topic", t);
    topics_[spec.name] = TopicEntry{t, spec.wire_type_name()};
    return t;
  }

  // PARTITION is a publisher/subscriber policy: one publisher (subscriber) per partition list,
  // made on first use, deleted with the participant. Writers and readers are created in it.
  dds_entity_t group_for(std::map<std::vector<std::string>, dds_entity_t>& groups,
                         const std::vector<std::string>& partitions, bool publisher) {
    std::lock_guard<std::mutex> lock(topics_mutex_);
    auto it = groups.find(partitions);
    if (it != groups.end()) return it->second;
    cyclonedds::QosPtr qos(dds_create_qos());
    std::vector<const char*> names;
    for (const std::string& n : partitions) names.push_back(n.c_str());
    if (!names.empty()) dds_qset_partition(qos.get(), static_cast<uint32_t>(names.size()), names.data());
    const dds_entity_t g = publisher ? dds_create_publisher(participant_, qos.get(), nullptr)
                                     : dds_create_subscriber(participant_, qos.get(), nullptr);
    if (g < 0) {
      std::string list;
      for (const std::string& n : partitions) list += (list.empty() ? "'" : ", '") + n + "'";
      fail_rc("cyclonedds: participant '" + options_.name + "', partitions [" + list + "]",
              publisher ? "dds_create_publisher" : "dds_create_subscriber", g);
    }
    return groups.emplace(partitions, g).first->second;
  }

  struct TopicEntry {
    dds_entity_t handle;
    std::string type_name;
  };

  ParticipantOptions options_;
  DomainLease domain_;
  dds_entity_t participant_ = 0;
  Notifier notifier_;
  PendingFlushes flushes_;
  std::mutex topics_mutex_;
  std::map<std::string, TopicEntry> topics_;
  std::map<std::vector<std::string>, dds_entity_t> publishers_, subscribers_;
};

}  // namespace

std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantOptions& options) {
  if (options.domain_id > 230)
    throw TransportError("cyclonedds: domain id " + std::to_string(options.domain_id) +
                         " is out of range (0..230: RTPS port 7400 + 250 * id must fit in 16 bits)");
  return std::make_unique<CycloneParticipant>(options);
}

const char* cyclonedds_library_version() { return DDS_VERSION; }

}  // namespace tandem::transport
