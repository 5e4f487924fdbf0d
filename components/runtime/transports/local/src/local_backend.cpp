// The local backend: an in-process bus, one per domain id, shared by every local participant
// of the process. Samples are never serialised: a write clones the project struct once
// (TypeOps::clone) and every matched reader holds a reference to that one copy.
//
// It is the reference for the QoS semantics the conformance suite checks on every vendor:
// - matching by topic name and type name, with DDS request-vs-offered checks (qos_rules.hpp);
//   an incompatible pair does not match and both sides count incompatible_qos; a pair with no
//   partition in common (qos_rules.hpp partitions_match, the vendors' rule) does not match either;
// - keyed instances (TypeOps::key), KEEP_LAST depth per instance, KEEP_ALL bounded by the
//   resource limits (a RELIABLE writer blocks up to max_blocking_time for room, then fails;
//   a BEST_EFFORT reader rejects the sample and counts it);
// - TRANSIENT_LOCAL: the writer keeps the last durability_service_depth samples per instance
//   and replays them, oldest first, to a TRANSIENT_LOCAL reader that matches later;
// - lifespan (samples expire at take), deadline missed (per instance, both sides) and
//   MANUAL_BY_TOPIC liveliness (lapses when the writer neither writes nor asserts within its
//   lease), driven by one timer thread that starts with the first timed entity;
// - the reader's participant Notifier is signalled on data, match, liveliness and deadline
//   events (the writer's on match changes).
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "backends.hpp"
#include "tandem/transport/qos_rules.hpp"
#include "tandem/transport/wall_clock.hpp"

namespace tandem::transport {

namespace {

using Clock = std::chrono::steady_clock;

bool finite(int64_t ns) { return ns != kInfiniteNs; }
Clock::duration to_duration(int64_t ns) { return std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds(ns)); }

struct Sample {
  uint64_t seq = 0;
  Clock::time_point written;  // set only when the writer has a finite lifespan
  std::shared_ptr<const void> data;
  uint64_t key = 0;  // TypeOps::key
};

struct WriterEnt;
struct ReaderEnt;

struct TopicEnt {
  std::string type_name;
  std::vector<WriterEnt*> writers;
  std::vector<ReaderEnt*> readers;
};

// What a writer's and a reader's entity share: where it is and how it was made.
struct EndpointEnt {
  uint32_t domain = 0;
  TopicSpec topic;
  QosProfile qos;
  TypeOps ops;
  std::shared_ptr<Notifier> notifier;
};

struct WriterEnt : EndpointEnt {
  std::vector<ReaderEnt*> matched;
  WriterStatus status;
  // Instances this writer has written (resource_limits.max_instances), with the samples kept
  // for late joiners (TRANSIENT_LOCAL only) and the offered-deadline due time.
  struct Instance {
    std::deque<Sample> kept;
    Clock::time_point deadline_due = Clock::time_point::max();
  };
  std::unordered_map<uint64_t, Instance> instances;
  std::size_t kept_total = 0;
  // Copies of written samples, reused once no reader, history or taker holds them any more:
  // a write in the step loop allocates no sample.
  std::vector<std::shared_ptr<void>> pool;
  std::size_t pool_next = 0;
  bool alive = true;
  Clock::time_point lease_due = Clock::time_point::max();  // MANUAL_BY_TOPIC with a finite lease
};

struct ReaderEnt : EndpointEnt {
  std::vector<WriterEnt*> matched;
  ReaderStatus status;
  // Samples in arrival order, plus each instance's samples (oldest first) for KEEP_LAST eviction.
  // Nodes leaving `order` are spliced into `spare` and back, so the list allocates no node
  // in the step loop.
  std::list<Sample> order, spare;
  struct Instance {
    std::deque<std::list<Sample>::iterator> samples;
    Clock::time_point deadline_due = Clock::time_point::max();
  };
  std::unordered_map<uint64_t, Instance> instances;
};

// Moves the node at `it` out of r.order into the spare list (its sample's data is released).
void recycle(ReaderEnt& r, std::list<Sample>::iterator it) {
  it->data.reset();
  r.spare.splice(r.spare.end(), r.order, it);
}

class Bus {
 public:
  static Bus& instance() {
    // Leaked on purpose: the timer thread may still wait on it while statics are destroyed.
    static Bus* bus = new Bus;
    return *bus;
  }

  std::mutex mutex;
  std::condition_variable room_cv;   // a reader took samples: blocked reliable writers retry
  std::condition_variable timer_cv;  // a due time moved earlier, or a timed entity appeared
  std::map<std::pair<uint32_t, std::string>, TopicEnt> topics;
  uint64_t next_seq = 0;
  Clock::time_point timer_wake = Clock::time_point::max();
  bool timer_running = false;

  TopicEnt& topic_for(uint32_t domain, const TopicSpec& spec, const char* what) {
    auto& t = topics[{domain, spec.name}];
    if (t.writers.empty() && t.readers.empty()) t.type_name = spec.type_name;
    if (t.type_name != spec.type_name) {
      throw TransportError("local: cannot create a " + std::string(what) + " of type '" + spec.type_name +
                           "' on topic '" + spec.name + "' in domain " + std::to_string(domain) +
                           ": the topic already has type '" + t.type_name + "'");
    }
    return t;
  }

  void release_topic(uint32_t domain, const std::string& name) {
    auto it = topics.find({domain, name});
    if (it != topics.end() && it->second.writers.empty() && it->second.readers.empty()) topics.erase(it);
  }

  // Called with the lock held whenever a due time is set.
  void arm_timer(Clock::time_point due) {
    if (due == Clock::time_point::max()) return;
    if (!timer_running) {
      timer_running = true;
      std::thread([this] { timer_loop(); }).detach();
    }
    if (due < timer_wake) timer_cv.notify_all();
  }

  void timer_loop();
};

// --- matching -----------------------------------------------------------------------------

// `it`: r.instances.find(key), looked up once by the caller.
bool has_room(const ReaderEnt& r, std::unordered_map<uint64_t, ReaderEnt::Instance>::const_iterator it) {
  const std::size_t in_instance = it == r.instances.end() ? 0 : it->second.samples.size();
  if (it == r.instances.end() && r.qos.max_instances != kUnlimited &&
      r.instances.size() >= static_cast<std::size_t>(r.qos.max_instances))
    return false;
  if (r.qos.history == HistoryKind::KeepLast && in_instance >= static_cast<std::size_t>(r.qos.history_depth))
    return true;  // the oldest sample of the instance makes room
  if (r.qos.max_samples_per_instance != kUnlimited &&
      in_instance >= static_cast<std::size_t>(r.qos.max_samples_per_instance))
    return false;
  if (r.qos.max_samples != kUnlimited && r.order.size() >= static_cast<std::size_t>(r.qos.max_samples)) return false;
  return true;
}
bool has_room(const ReaderEnt& r, uint64_t key) { return has_room(r, r.instances.find(key)); }

// Inserts one sample into a reader's cache (the caller checked has_room or accepts rejection).
void insert(ReaderEnt& r, const Sample& s, Clock::time_point now) {
  auto it = r.instances.find(s.key);
  if (!has_room(r, it)) {
    ++r.status.samples_rejected_total;
    return;
  }
  if (it == r.instances.end()) it = r.instances.try_emplace(s.key).first;
  auto& inst = it->second;
  if (r.qos.history == HistoryKind::KeepLast && inst.samples.size() >= static_cast<std::size_t>(r.qos.history_depth)) {
    recycle(r, inst.samples.front());
    inst.samples.pop_front();
  }
  if (r.spare.empty()) {
    r.order.push_back(s);
  } else {
    r.spare.front() = s;
    r.order.splice(r.order.end(), r.spare, r.spare.begin());
  }
  inst.samples.push_back(std::prev(r.order.end()));
  if (finite(r.qos.deadline_ns)) {
    inst.deadline_due = now + to_duration(r.qos.deadline_ns);
    Bus::instance().arm_timer(inst.deadline_due);
  }
  r.notifier->notify();
}

void replay_kept(const WriterEnt& w, ReaderEnt& r, Clock::time_point now) {
  std::vector<const Sample*> kept;
  for (const auto& [key, inst] : w.instances)
    for (const auto& s : inst.kept) kept.push_back(&s);
  std::sort(kept.begin(), kept.end(), [](const Sample* a, const Sample* b) { return a->seq < b->seq; });
  for (const Sample* s : kept) {
    if (finite(w.qos.lifespan_ns) && now - s->written > to_duration(w.qos.lifespan_ns)) continue;
    insert(r, *s, now);
  }
}

void connect(WriterEnt& w, ReaderEnt& r) {
  if (w.domain != r.domain) return;
  if (!partitions_match(w.qos.partitions, r.qos.partitions)) return;  // no partition in common: no match, no fault
  if (rxo_mismatch(w.qos, r.qos)) {
    ++w.status.incompatible_qos_total;
    ++r.status.incompatible_qos_total;
    w.notifier->notify();
    r.notifier->notify();
    return;
  }
  w.matched.push_back(&r);
  r.matched.push_back(&w);
  ++w.status.matched_readers;
  ++r.status.matched_writers;
  if (w.alive) ++r.status.alive_writers;
  if (w.qos.durability == Durability::TransientLocal && r.qos.durability == Durability::TransientLocal)
    replay_kept(w, r, Clock::now());
  w.notifier->notify();
  r.notifier->notify();
}

void disconnect(WriterEnt& w, ReaderEnt& r) {
  auto wi = std::find(w.matched.begin(), w.matched.end(), &r);
  if (wi == w.matched.end()) return;
  w.matched.erase(wi);
  r.matched.erase(std::find(r.matched.begin(), r.matched.end(), &w));
  --w.status.matched_readers;
  --r.status.matched_writers;
  if (w.alive) --r.status.alive_writers;
  w.notifier->notify();
  r.notifier->notify();
}

void set_alive(WriterEnt& w, bool alive) {
  if (w.alive == alive) return;
  w.alive = alive;
  if (!alive) ++w.status.liveliness_lost_total;
  for (ReaderEnt* r : w.matched) {
    if (alive) {
      ++r->status.alive_writers;
    } else {
      --r->status.alive_writers;
      ++r->status.not_alive_writers_total;
    }
    r->notifier->notify();
  }
}

// Writing or asserting renews a MANUAL_BY_TOPIC lease (AUTOMATIC leases are renewed by the
// bus itself, so an AUTOMATIC writer stays alive as long as it exists).
void renew_lease(WriterEnt& w, Clock::time_point now) {
  if (w.qos.liveliness != LivelinessKind::ManualByTopic || !finite(w.qos.liveliness_lease_ns)) return;
  w.lease_due = now + to_duration(w.qos.liveliness_lease_ns);
  set_alive(w, true);
  Bus::instance().arm_timer(w.lease_due);
}

void Bus::timer_loop() {
  std::unique_lock<std::mutex> lock(mutex);
  for (;;) {
    const auto now = Clock::now();
    Clock::time_point next = Clock::time_point::max();
    for (auto& [id, topic] : topics) {
      for (WriterEnt* w : topic.writers) {
        if (w->lease_due <= now && w->alive) {
          w->lease_due = Clock::time_point::max();
          set_alive(*w, false);
        }
        next = std::min(next, w->lease_due);
        if (finite(w->qos.deadline_ns)) {
          for (auto& [key, inst] : w->instances) {
            while (inst.deadline_due <= now) {
              ++w->status.deadline_missed_total;
              inst.deadline_due += to_duration(w->qos.deadline_ns);
              w->notifier->notify();
            }
            next = std::min(next, inst.deadline_due);
          }
        }
      }
      for (ReaderEnt* r : topic.readers) {
        if (!finite(r->qos.deadline_ns)) continue;
        for (auto& [key, inst] : r->instances) {
          while (inst.deadline_due <= now) {
            ++r->status.deadline_missed_total;
            inst.deadline_due += to_duration(r->qos.deadline_ns);
            r->notifier->notify();
          }
          next = std::min(next, inst.deadline_due);
        }
      }
    }
    timer_wake = next;
    if (next == Clock::time_point::max()) {
      timer_cv.wait(lock);
    } else {
      timer_cv.wait_until(lock, next);
    }
  }
}

void check_qos(const char* what, const TopicSpec& topic, const TypeOps& ops, const QosProfile& qos) {
  if (!topic.foreign_type_name.empty()) {
    throw TransportError("local: " + std::string(what) + " on topic '" + topic.name + "' under the foreign type name '" +
                         topic.foreign_type_name + "': only a DDS backend (fastdds, cyclonedds) reaches another "
                         "graph; the local transport has no network");
  }
  if (topic.type_name != ops.type_name) {
    throw TransportError("local: " + std::string(what) + " on topic '" + topic.name + "': topic type '" +
                         topic.type_name + "' differs from the sample type '" + ops.type_name + "'");
  }
  if (auto why = qos_inconsistency(qos)) {
    throw TransportError("local: " + std::string(what) + " on topic '" + topic.name + "': QoS profile '" + qos.name +
                         "' is inconsistent: " + *why);
  }
}

// Puts a writer's or reader's entity on its topic (the mirror of leave_topic): checked,
// listed, and matched with every peer already there (`match_all`, bus lock held).
template <class Ent, class MatchAll>
void join_topic(Ent& e, const char* what, uint32_t domain, const TopicSpec& topic, const TypeOps& ops,
                const QosProfile& qos, std::shared_ptr<Notifier> notifier, std::vector<Ent*> TopicEnt::*list,
                const MatchAll& match_all) {
  check_qos(what, topic, ops, qos);
  static_cast<EndpointEnt&>(e) = EndpointEnt{domain, topic, qos, ops, std::move(notifier)};
  Bus& bus = Bus::instance();
  std::lock_guard<std::mutex> lock(bus.mutex);
  TopicEnt& t = bus.topic_for(domain, topic, what);
  (t.*list).push_back(&e);
  match_all(t);
}

// Takes a writer's or reader's entity off its topic: unmatched from every peer (`unmatch_first`
// drops e.matched.front()), out of the topic's list, and the topic released when unused.
template <class Ent, class Unmatch>
void leave_topic(Ent& e, std::vector<Ent*> TopicEnt::*list, const Unmatch& unmatch_first) {
  Bus& bus = Bus::instance();
  std::lock_guard<std::mutex> lock(bus.mutex);
  TopicEnt& t = bus.topics[{e.domain, e.topic.name}];
  while (!e.matched.empty()) unmatch_first();
  std::vector<Ent*>& v = t.*list;
  v.erase(std::find(v.begin(), v.end(), &e));
  bus.release_topic(e.domain, e.topic.name);
  bus.room_cv.notify_all();
}

// --- entities -------------------------------------------------------------------------------

class LocalWriter final : public ErasedWriter {
 public:
  LocalWriter(uint32_t domain, const TopicSpec& topic, const TypeOps& ops, const QosProfile& qos,
              std::shared_ptr<Notifier> notifier) {
    join_topic(e_, "writer", domain, topic, ops, qos, std::move(notifier), &TopicEnt::writers, [this](TopicEnt& t) {
      renew_lease(e_, Clock::now());
      for (ReaderEnt* r : t.readers) connect(e_, *r);
    });
  }

  ~LocalWriter() override {
    leave_topic(e_, &TopicEnt::writers, [this] { disconnect(e_, *e_.matched.front()); });
  }

  void write(const void* sample) override {
    Bus& bus = Bus::instance();
    Sample s;
    s.key = e_.ops.key(sample);
    std::unique_lock<std::mutex> lock(bus.mutex);
    s.data = copy_of(sample);
    auto inst_it = e_.instances.find(s.key);
    const bool new_instance = inst_it == e_.instances.end();
    if (new_instance && e_.qos.max_instances != kUnlimited &&
        e_.instances.size() >= static_cast<std::size_t>(e_.qos.max_instances)) {
      throw TransportError("local: write on topic '" + e_.topic.name + "' (profile '" + e_.qos.name +
                           "'): a new instance exceeds resource_limits.max_instances " +
                           std::to_string(e_.qos.max_instances));
    }
    // RELIABLE: wait up to max_blocking_time until every matched reliable reader has room.
    if (e_.qos.reliability == Reliability::Reliable) {
      auto all_room = [&] {
        for (ReaderEnt* r : e_.matched)
          if (r->qos.reliability == Reliability::Reliable && !has_room(*r, s.key)) return false;
        return true;
      };
      if (!all_room()) {
        if (!bus.room_cv.wait_until(lock, Clock::now() + to_duration(e_.qos.max_blocking_time_ns), all_room)) {
          throw TransportError("local: write on topic '" + e_.topic.name + "' (profile '" + e_.qos.name +
                               "') timed out after max_blocking_time: a reliable reader's history is full");
        }
        inst_it = e_.instances.find(s.key);  // the lock was released while waiting
      }
    }
    // The clock only for the policies that need it (lifespan, deadline, a manual lease).
    bool timed = finite(e_.qos.lifespan_ns) || finite(e_.qos.deadline_ns) ||
                 (e_.qos.liveliness == LivelinessKind::ManualByTopic && finite(e_.qos.liveliness_lease_ns));
    for (const ReaderEnt* r : e_.matched) timed = timed || finite(r->qos.lifespan_ns) || finite(r->qos.deadline_ns);
    const auto now = timed ? Clock::now() : Clock::time_point{};
    s.seq = ++bus.next_seq;
    s.written = now;
    if (inst_it == e_.instances.end()) inst_it = e_.instances.try_emplace(s.key).first;
    auto& inst = inst_it->second;
    if (e_.qos.durability == Durability::TransientLocal) {
      const std::size_t keep =
          e_.qos.history == HistoryKind::KeepLast
              ? static_cast<std::size_t>(e_.qos.durability_service_depth)
              : (e_.qos.max_samples_per_instance == kUnlimited ? SIZE_MAX
                                                               : static_cast<std::size_t>(e_.qos.max_samples_per_instance));
      if (e_.qos.history == HistoryKind::KeepAll &&
          (inst.kept.size() >= keep ||
           (e_.qos.max_samples != kUnlimited && e_.kept_total >= static_cast<std::size_t>(e_.qos.max_samples)))) {
        throw TransportError("local: write on topic '" + e_.topic.name + "' (profile '" + e_.qos.name +
                             "'): KEEP_ALL transient-local history is full (resource_limits)");
      }
      inst.kept.push_back(s);
      ++e_.kept_total;
      while (inst.kept.size() > keep) {
        inst.kept.pop_front();
        --e_.kept_total;
      }
      if (finite(e_.qos.lifespan_ns)) {
        while (!inst.kept.empty() && now - inst.kept.front().written > to_duration(e_.qos.lifespan_ns)) {
          inst.kept.pop_front();
          --e_.kept_total;
        }
      }
    }
    if (finite(e_.qos.deadline_ns)) {
      inst.deadline_due = now + to_duration(e_.qos.deadline_ns);
      bus.arm_timer(inst.deadline_due);
    }
    renew_lease(e_, now);
    for (ReaderEnt* r : e_.matched) insert(*r, s, now);
  }

  WriterStatus status() override {
    std::lock_guard<std::mutex> lock(Bus::instance().mutex);
    return e_.status;
  }
  QosProfile qos_readback() override { return e_.qos; }
  void assert_liveliness() override {
    std::lock_guard<std::mutex> lock(Bus::instance().mutex);
    renew_lease(e_, Clock::now());
  }

 private:
  // A copy of `sample` in a pooled object no one else holds (bus lock held: readers release
  // their references under it, also in take(), so their reads happen before this reuse).
  std::shared_ptr<const void> copy_of(const void* sample) {
    auto& pool = e_.pool;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      std::shared_ptr<void>& p = pool[(e_.pool_next + i) % pool.size()];
      if (p.use_count() == 1) {
        e_.pool_next = (e_.pool_next + i + 1) % pool.size();
        e_.ops.assign(p.get(), sample);
        return p;
      }
    }
    pool.emplace_back(e_.ops.clone(sample), e_.ops.destroy);
    return pool.back();
  }
  WriterEnt e_;
};

class LocalReader final : public ErasedReader {
 public:
  LocalReader(uint32_t domain, const TopicSpec& topic, const TypeOps& ops, const QosProfile& qos,
              std::shared_ptr<Notifier> notifier) {
    join_topic(e_, "reader", domain, topic, ops, qos, std::move(notifier), &TopicEnt::readers, [this](TopicEnt& t) {
      for (WriterEnt* w : t.writers) connect(*w, e_);
    });
  }

  ~LocalReader() override {
    leave_topic(e_, &TopicEnt::readers, [this] { disconnect(*e_.matched.front(), e_); });
  }

  std::size_t take(const std::function<void(const void*)>& sink, std::size_t max_samples) override {
    // Move the samples out under the lock, hand them to the sink outside it (the sink may
    // write to another topic of this bus).
    std::vector<std::shared_ptr<const void>>& taken = taken_;  // reused: no allocation per take
    Bus& bus = Bus::instance();
    {
      std::lock_guard<std::mutex> lock(bus.mutex);
      taken.clear();  // what a sink that threw left here (released under the lock, as below)
      const bool lifespan = finite(e_.qos.lifespan_ns);
      const auto now = lifespan ? Clock::now() : Clock::time_point{};
      while (!e_.order.empty() && taken.size() < max_samples) {
        Sample& s = e_.order.front();
        auto& inst = e_.instances[s.key];
        const bool expired = lifespan && now - s.written > to_duration(e_.qos.lifespan_ns);
        if (!expired) taken.push_back(std::move(s.data));
        inst.samples.pop_front();
        recycle(e_, e_.order.begin());
      }
    }
    if (!taken.empty()) bus.room_cv.notify_all();
    for (const auto& p : taken) sink(p.get());
    const std::size_t n = taken.size();
    if (n > 0) {
      // The references go under the bus lock, so that the sink's reads of the samples happen
      // before the writer's pool reuses them: the writer sees a free object through
      // use_count(), a relaxed load that orders nothing (TSan reported the race).
      std::lock_guard<std::mutex> lock(bus.mutex);
      taken.clear();
    }
    return n;
  }

  // Local samples are never serialised on the bus; the raw path encodes them with the neutral
  // XCDR1 encoder, which yields the bytes the DDS vendors put on the wire.
  std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) override {
    return take(
        [&](const void* p) {
          e_.ops.to_cdr(p, raw_buffer_);
          RawSample r;
          r.data = raw_buffer_.data();
          r.size = raw_buffer_.size();
          r.reception_timestamp_ns = realtime_ns();
          sink(r);
        },
        max_samples);
  }

  ReaderStatus status() override {
    std::lock_guard<std::mutex> lock(Bus::instance().mutex);
    return e_.status;
  }
  QosProfile qos_readback() override { return e_.qos; }

 private:
  ReaderEnt e_;
  std::vector<std::shared_ptr<const void>> taken_;
  std::vector<uint8_t> raw_buffer_;
};

class LocalParticipant final : public Participant {
 public:
  explicit LocalParticipant(const ParticipantOptions& o) : domain_(o.domain_id), notifier_(std::make_shared<Notifier>()) {}
  Vendor vendor() const override { return Vendor::Local; }
  uint32_t domain_id() const override { return domain_; }
  Notifier& notifier() override { return *notifier_; }
  std::unique_ptr<ErasedWriter> create_writer_erased(const TopicSpec& topic, const TypeOps& ops,
                                                     const QosProfile& qos) override {
    return std::make_unique<LocalWriter>(domain_, topic, ops, qos, notifier_);
  }
  std::unique_ptr<ErasedReader> create_reader_erased(const TopicSpec& topic, const TypeOps& ops,
                                                     const QosProfile& qos) override {
    return std::make_unique<LocalReader>(domain_, topic, ops, qos, notifier_);
  }

 private:
  uint32_t domain_;
  // Shared with the entities, so a reader that outlives its participant by mistake still
  // signals a live object.
  std::shared_ptr<Notifier> notifier_;
};

}  // namespace

std::unique_ptr<Participant> make_local_participant(const ParticipantOptions& options) {
  return std::make_unique<LocalParticipant>(options);
}

// No network, so nothing is secured here (make_participant refuses a secured local participant).
VendorCapabilities local_capabilities() { return {}; }

}  // namespace tandem::transport
