// Internal to the Fast DDS backend: the writers and readers of the transport API over Fast DDS
// DataWriters and DataReaders, their listeners, and the lifeline they share with the
// participant that made them (fastdds_participant.cpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "tandem/transport/transport.hpp"
#include "tandem_fastdds_registry.hpp"

namespace tandem::transport::fastdds_detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

/// The enumerator name of a Fast DDS return code, for error messages.
const char* rc_name(const ReturnCode_t& rc);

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

inline void delete_entity(dds::Publisher* p, dds::DataWriter* w) { p->delete_datawriter(w); }
inline void delete_entity(dds::Subscriber* s, dds::DataReader* r) { s->delete_datareader(r); }

/// What a writer and a reader share: the lifeline, their publisher or subscriber, the type's
/// registry entry, the names, the listener, and the fastddsgen sample they convert through.
/// The vendor entity is deleted only while the participant is alive (Lifeline).
template <class Group, class Entity, class Listener>
class FastEndpoint {
 public:
  FastEndpoint(const FastEndpoint&) = delete;
  FastEndpoint& operator=(const FastEndpoint&) = delete;
  Listener* listener() { return &listener_; }
  Entity* entity() { return entity_; }

 protected:
  FastEndpoint(std::shared_ptr<Lifeline> life, Group* group, const fastdds_gen::TypeEntry* entry, std::string topic,
               std::string profile, Notifier& n)
      : life_(std::move(life)), group_(group), entry_(entry), topic_(std::move(topic)), profile_(std::move(profile)),
        listener_(n), fast_sample_(entry->new_fast()) {}
  ~FastEndpoint() {
    {
      std::lock_guard<std::mutex> lock(life_->mutex);
      if (entity_ != nullptr && life_->participant_alive) {
        entity_->set_listener(nullptr);
        delete_entity(group_, entity_);
      }
    }
    entry_->delete_fast(fast_sample_);
  }

  std::shared_ptr<Lifeline> life_;
  Group* group_;
  const fastdds_gen::TypeEntry* entry_;
  std::string topic_, profile_;
  Listener listener_;
  Entity* entity_ = nullptr;
  std::mutex mutex_;  // one write() or take() at a time: they share fast_sample_
  void* fast_sample_;
};

class FastWriter final : public ErasedWriter, public FastEndpoint<dds::Publisher, dds::DataWriter, WriterListener> {
 public:
  FastWriter(std::shared_ptr<Lifeline> life, dds::Publisher* publisher, const fastdds_gen::TypeEntry* entry,
             std::string topic, std::string profile, Notifier& n)
      : FastEndpoint(std::move(life), publisher, entry, std::move(topic), std::move(profile), n) {}
  void attach(dds::DataWriter* w) { entity_ = w; }

  void write(const void* sample) override;
  WriterStatus status() override;
  QosProfile qos_readback() override;
  void assert_liveliness() override;
};

class FastReader final : public ErasedReader, public FastEndpoint<dds::Subscriber, dds::DataReader, ReaderListener> {
 public:
  FastReader(std::shared_ptr<Lifeline> life, dds::Subscriber* subscriber, const fastdds_gen::TypeEntry* entry,
             std::string topic, std::string profile, Notifier& n)
      : FastEndpoint(std::move(life), subscriber, entry, std::move(topic), std::move(profile), n),
        project_sample_(entry->new_project()) {}
  ~FastReader() override { entry_->delete_project(project_sample_); }
  void attach(dds::DataReader* r);

  std::size_t take(const std::function<void(const void*)>& sink, std::size_t max_samples) override;
  std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) override;
  ReaderStatus status() override;
  QosProfile qos_readback() override;

 private:
  void* project_sample_;
  // Samples take() dropped: payloads that do not decode (raw_capture.hpp) and samples outside the IDL.
  std::atomic<int32_t> rejected_by_backend_{0};
  bool infinite_lease_ = false;
  std::vector<uint8_t> raw_buffer_;
};

}  // namespace tandem::transport::fastdds_detail
