// The component contract.
//
// A component is a thin shell over a middleware-free core. It declares its ports once
// (topic, instance key, frame schedule, latency), publishes its step-0 frames in initialize(),
// and in step() reads the frames the executor hands it, calls its core and publishes the
// frames of the next step. It never waits, never reads the clock and never touches a vendor:
// the executor (lock-step or asynchronous) owns time and data.
//
// Lock-step wait rule (dds-runtime.md B.1.4): at iteration k, for every input port whose
// `needed_at` schedule contains k, the executor hands the component exactly the frame
// (key, s*) with s* = the latest step of the port's frame schedule at or before k - latency,
// never "the latest that arrived". Frames published during iteration k carry step k + 1
// (step 0 during initialize()). Latency -1 names the frame the producer publishes in the same
// iteration k (step k + 1): a sequential dependency, as in Gauss-Seidel coupling; the consumer
// then waits for the producer's iteration k.
#pragma once
#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tandem/msg/messages.hpp"
#include "tandem/runtime/schedule.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/transport.hpp"

namespace tandem::runtime {

/// The run mode selects the executor and the QoS profile library (idl/topics.json).
using RunMode = transport::RunMode;

struct RosterMember {
  uint32_t component_id = 0;
  std::string name;  // instance name, e.g. "heli1"
  std::string kind;  // registered kind, e.g. "helicopter"
};

/// What a component is built from.
struct ComponentContext {
  std::string name;
  std::string kind;
  uint32_t component_id = 0;
  nlohmann::json scenario;  // the effective scenario (defaults plus overrides)
  nlohmann::json settings;  // this instance's settings from the deployment, e.g. {"vehicle_id": 1}
  std::vector<RosterMember> roster;
  RunMode mode = RunMode::Lockstep;
  uint64_t seed = 0;        // derived from the run seed and the component id
};

template <class T>
struct InputHandle {
  std::size_t index = SIZE_MAX;
};
template <class T>
struct OutputHandle {
  std::size_t index = SIZE_MAX;
};

struct InputOptions {
  std::optional<uint32_t> key;                   // instance (vehicle_id, source_id, ...); none = unkeyed
  Schedule frames = Schedule::every_step();      // steps at which the producer publishes frames
  Schedule needed_at = Schedule::every_step();   // iterations at which this component needs it
  int64_t latency_steps = 0;                     // L >= -1: use the frame for k - L
  std::optional<int64_t> max_age_ns;             // async runs: older frames count as missing
                                                 // (default: the topic profile's deadline)
  /// Async runs: a source outside tandem (a tracker, another team's application). Its samples
  /// are accepted without the run id and without lock-step headers (step, producer, stamp):
  /// an outside application cannot know them. The component judges their content itself, so
  /// the header's age does not apply, and the component does not wait for it to start.
  bool external = false;
  /// Async runs: hand the component every sample received since its last iteration
  /// (StepIO::get_all), not only the latest: event topics whose samples are updates of
  /// different instances under one slot key (single obstacle tracks).
  bool every_sample = false;
};

// ---- helpers over the generated structs -------------------------------------------------

template <class T>
concept FramedMessage = requires(T m) { m.header.step; };

/// The value of the first @key field (0 for unkeyed types).
template <class T>
uint32_t message_key(const T& m) {
  uint32_t key = 0;
  bool found = false;
  T::visit(m, [&](const msg::FieldInfo& info, const auto& field) {
    using F = std::decay_t<decltype(field)>;
    if constexpr (std::is_integral_v<F>) {
      if (info.key && !found) {
        key = static_cast<uint32_t>(field);
        found = true;
      }
    }
  });
  return key;
}

// ---- the executor-side port machinery (components only use the handles) -----------------

/// A received frame with what the executor needs to file it.
struct ReceivedFrame {
  uint32_t key = 0;
  Step step = 0;
  uint32_t producer_id = 0;
  uint64_t run_id = 0;
  int64_t stamp_ns = 0;
  std::shared_ptr<const void> sample;
};

/// Receives every sample of a topic as its wire payload, before it is filed (a recorder's tap).
using RawTap = std::function<void(const transport::RawSample&)>;

class TopicInputBase {
 public:
  virtual ~TopicInputBase() = default;
  virtual void poll(const std::function<void(ReceivedFrame&&)>& sink) = 0;
  virtual transport::ReaderStatus status() = 0;
  /// From now on, poll() takes the wire payloads, hands each to `tap`, and decodes it for filing.
  virtual void set_tap(RawTap tap) = 0;
};

template <class T>
class TopicInput final : public TopicInputBase {
 public:
  explicit TopicInput(transport::Reader<T> reader) : reader_(std::move(reader)) {}
  void poll(const std::function<void(ReceivedFrame&&)>& sink) override {
    if (tap_) {
      reader_.take_raw([&](const transport::RawSample& raw) {
        tap_(raw);
        std::shared_ptr<T>& held = free_frame();
        try {
          transport::xcdr1::decode(raw.data, raw.size, *held);
        } catch (const transport::xcdr1::DecodeError&) {
          return;  // the tap has recorded it; a payload that is not a T is never filed
        }
        hand(sink, held);
      });
      return;
    }
    reader_.take_each([&](const T& m) {
      std::shared_ptr<T>& held = free_frame();
      *held = m;  // copy-assign: a frame's sequences keep their capacity
      hand(sink, held);
    });
  }
  transport::ReaderStatus status() override { return reader_.status(); }
  void set_tap(RawTap tap) override { tap_ = std::move(tap); }

 private:
  // Frames are recycled, so the step loop allocates none once the pool covers the frames in
  // flight (those the executor still buffers or hands out): a pooled frame is free again when
  // the pool holds its only reference.
  static void hand(const std::function<void(ReceivedFrame&&)>& sink, const std::shared_ptr<T>& held) {
    const T& m = *held;
    if constexpr (FramedMessage<T>) {
      sink(ReceivedFrame{message_key(m), m.header.step, m.header.producer_id, m.header.run_id, m.header.stamp_ns, held});
    } else {  // a type without a frame header (events from outside): only an async external input
      sink(ReceivedFrame{message_key(m), 0, 0, 0, 0, held});
    }
  }
  std::shared_ptr<T>& free_frame() {
    for (std::size_t i = 0; i < pool_.size(); ++i) {
      std::shared_ptr<T>& p = pool_[(next_ + i) % pool_.size()];
      if (p.use_count() == 1) {
        next_ = (next_ + i + 1) % pool_.size();
        return p;
      }
    }
    pool_.push_back(std::make_shared<T>());
    return pool_.back();
  }
  transport::Reader<T> reader_;
  RawTap tap_;
  std::vector<std::shared_ptr<T>> pool_;
  std::size_t next_ = 0;
};

/// A topic that is only tapped (recorded), never filed into an input slot.
class RawTopicInput final : public TopicInputBase {
 public:
  RawTopicInput(std::unique_ptr<transport::ErasedReader> reader, RawTap tap)
      : reader_(std::move(reader)), tap_(std::move(tap)) {}
  void poll(const std::function<void(ReceivedFrame&&)>&) override { reader_->take_raw(tap_, SIZE_MAX); }
  transport::ReaderStatus status() override { return reader_->status(); }
  void set_tap(RawTap tap) override { tap_ = std::move(tap); }

 private:
  std::unique_ptr<transport::ErasedReader> reader_;
  RawTap tap_;
};

/// A slot's buffered frames by step, ascending (lock-step). A sorted vector: frames arrive in
/// step order, a slot holds at most the flow-control window, and its storage is reused, so
/// filing and consuming frames allocate nothing in the step loop (a std::map did per frame).
class FrameBuffer {
 public:
  using Entry = std::pair<Step, ReceivedFrame>;
  /// False if a frame of that step is already buffered.
  bool emplace(Step step, const ReceivedFrame& f) {
    auto it = lower(step);
    if (it != v_.end() && it->first == step) return false;
    v_.emplace(it, step, f);
    return true;
  }
  std::size_t count(Step step) const { return find(step) ? 1 : 0; }
  const ReceivedFrame& at(Step step) const {
    const ReceivedFrame* f = find(step);
    if (!f) throw std::out_of_range("FrameBuffer::at: no frame of step " + std::to_string(step));
    return *f;
  }
  /// Drops every frame before `step`.
  void erase_before(Step step) { v_.erase(v_.begin(), lower(step)); }
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  Step first_step() const { return v_.front().first; }
  Step last_step() const { return v_.back().first; }

 private:
  std::vector<Entry>::iterator lower(Step step) {
    return std::lower_bound(v_.begin(), v_.end(), step, [](const Entry& e, Step s) { return e.first < s; });
  }
  const ReceivedFrame* find(Step step) const {
    auto it = std::lower_bound(v_.begin(), v_.end(), step, [](const Entry& e, Step s) { return e.first < s; });
    return it != v_.end() && it->first == step ? &it->second : nullptr;
  }
  std::vector<Entry> v_;
};

struct InputSlot {
  std::string topic;
  InputOptions options;
  int64_t max_age_ns = 0;
  // lock-step
  FrameBuffer buffered;
  Step floor = 0;          // frames below this step were consumed or skipped: one arriving now is a regression
  // both modes: what get() returns during the current iteration
  std::shared_ptr<const void> current;
  // async
  std::optional<ReceivedFrame> latest;
  int64_t latest_received_ns = 0;
  std::vector<std::shared_ptr<const void>> events;   // every_sample: received since the last iteration
  std::vector<std::shared_ptr<const void>> current_events;
  uint64_t stale_total = 0;                          // iterations at which the latest frame was too old
};

class OutputBase {
 public:
  virtual ~OutputBase() = default;
  /// Async start-up: writes the frames published in initialize() again, stamped now. A
  /// component that holds its initial state until its inputs arrive keeps them visible to
  /// readers that matched after initialize() (the async streams are volatile).
  virtual void republish_initial(int64_t stamp_ns) = 0;
  /// What the writer knows (matched readers), for the stall report.
  virtual transport::WriterStatus status() = 0;
  std::string topic;
  Schedule frames;
  std::optional<uint32_t> key;  // the one instance it writes, if the component named it
  /// Samples written so far per instance key (message_key), so a recorder's file can be
  /// checked against what the producers wrote.
  std::map<uint32_t, uint64_t> written;
};

template <FramedMessage T>
class Output final : public OutputBase {
 public:
  explicit Output(transport::Writer<T> w) : writer(std::move(w)) {}
  void republish_initial(int64_t stamp_ns) override {
    for (T& m : initial) {
      m.header.stamp_ns = stamp_ns;
      writer.write(m);
      ++written[message_key(m)];  // a sample on the wire like any other: the recorder's check counts it
    }
  }
  transport::WriterStatus status() override { return writer.status(); }
  transport::Writer<T> writer;
  std::vector<T> initial;  // the step-0 frames
};

/// Resolves a topic name to its QoS profile in the current run mode (from idl/topics.json and
/// qos/profiles.xml).
using QosResolver = std::function<transport::QosProfile(const std::string& topic)>;

/// The ports of one component. Built by the executor; the component's declare_ports() calls
/// input()/output() on it.
class PortSet {
 public:
  PortSet(transport::Participant& participant, QosResolver qos, RunMode mode)
      : participant_(participant), qos_(std::move(qos)), mode_(mode) {}

  template <class T>
  InputHandle<T> input(const std::string& topic, InputOptions options) {
    if constexpr (!FramedMessage<T>) {
      if (!options.external || mode_ != RunMode::Async)
        throw std::logic_error("input " + topic + ": a type without a frame header is only an external async input");
    }
    if (options.latency_steps < -1)
      throw std::logic_error("input " + topic + ": latency_steps " + std::to_string(options.latency_steps) +
                             " is below -1 (a frame the producer has not computed yet)");
    auto it = topic_inputs_.find(topic);
    const transport::QosProfile profile = qos_(topic);
    if (it == topic_inputs_.end()) {
      auto reader = participant_.create_reader<T>(topic, reader_qos(topic, profile));
      it = topic_inputs_.emplace(topic, std::make_unique<TopicInput<T>>(std::move(reader))).first;
      topic_order_.emplace_back(topic, it->second.get());
    }
    InputSlot slot;
    slot.topic = topic;
    slot.options = options;
    slot.max_age_ns = options.external ? transport::kInfiniteNs : options.max_age_ns.value_or(profile.deadline_ns);
    slots_.push_back(std::move(slot));
    return InputHandle<T>{slots_.size() - 1};
  }

  /// `key`: the one instance this output writes. A topic partitioned by key (idl/topics.json
  /// partition_by_key) needs it: its writer writes in that key's partition only.
  template <FramedMessage T>
  OutputHandle<T> output(const std::string& topic, Schedule frames, std::optional<uint32_t> key = std::nullopt) {
    transport::QosProfile profile = qos_(topic);
    if (const transport::TopicInfo* t = partitioned(topic)) {
      if (!key)
        throw std::logic_error("output " + topic + ": the topic is partitioned by key; the component must name the "
                               "key it writes");
      profile.partitions = t->writer_partitions(*key);
    }
    auto out = std::make_unique<Output<T>>(participant_.create_writer<T>(topic, profile));
    out->topic = topic;
    out->frames = frames;
    out->key = key;
    outputs_.push_back(std::move(out));
    return OutputHandle<T>{outputs_.size() - 1};
  }

  /// Hands every sample of `topic` to `tap` as its wire payload (transport::RawSample). A
  /// topic the component also reads keeps one reader, which then takes raw payloads and decodes
  /// them for filing; declare the inputs first. `history_depth` > 0 makes it a recorder's reader
  /// of its own (transport::recording_reader_qos: that deep per instance, no lifespan).
  void tap(const std::string& topic, const transport::TypeOps& ops, RawTap tap, int32_t history_depth = 0) {
    auto it = topic_inputs_.find(topic);
    if (it != topic_inputs_.end()) {
      if (history_depth > 0) throw std::logic_error("tap " + topic + ": a deeper history needs its own reader (no input)");
      it->second->set_tap(std::move(tap));
      return;
    }
    transport::QosProfile profile = qos_(topic);
    if (history_depth > 0) profile = transport::recording_reader_qos(profile, history_depth);
    auto reader = participant_.create_reader_erased(transport::TopicSpec{topic, ops.type_name}, ops,
                                                    reader_qos(topic, profile));
    auto in = topic_inputs_.emplace(topic, std::make_unique<RawTopicInput>(std::move(reader), std::move(tap))).first;
    topic_order_.emplace_back(topic, in->second.get());
  }

  RunMode mode() const { return mode_; }
  /// Signalled when any reader of the participant has data (for a component that drains its
  /// taps after the run, the recorder's finish()).
  transport::Notifier& participant_notifier() { return participant_.notifier(); }
  std::vector<InputSlot>& slots() { return slots_; }
  const std::vector<std::unique_ptr<OutputBase>>& outputs() const { return outputs_; }
  std::vector<std::unique_ptr<OutputBase>>& outputs() { return outputs_; }
  /// Topic readers in the order the component declared them (a fixed poll order).
  TopicInputBase& topic_input(const std::string& topic) { return *topic_inputs_.at(topic); }
  const std::vector<std::pair<std::string, TopicInputBase*>>& topic_inputs() const { return topic_order_; }

 private:
  static const transport::TopicInfo* partitioned(const std::string& topic) {
    const transport::TopicInfo* t = transport::default_topic_table().find(topic);
    return t && !t->partition_by_key.empty() ? t : nullptr;
  }
  static transport::QosProfile reader_qos(const std::string& topic, transport::QosProfile profile) {
    if (const transport::TopicInfo* t = partitioned(topic)) profile.partitions = t->reader_partitions();
    return profile;
  }
  transport::Participant& participant_;
  QosResolver qos_;
  RunMode mode_;
  std::map<std::string, std::unique_ptr<TopicInputBase>> topic_inputs_;
  std::vector<std::pair<std::string, TopicInputBase*>> topic_order_;
  std::vector<InputSlot> slots_;
  std::vector<std::unique_ptr<OutputBase>> outputs_;
};

/// What initialize() and step() see: the iteration, the inputs resolved for it, and the
/// outputs. The executor fills every frame header (producer, step, run id, stamp).
class StepIO {
 public:
  StepIO(PortSet& ports, uint32_t producer_id, uint64_t run_id, RunMode mode)
      : ports_(ports), producer_id_(producer_id), run_id_(run_id), mode_(mode) {}

  /// The iteration being computed (k); frames published now carry step k + 1.
  Step k() const { return k_; }
  /// [ns] simulated time of iteration k.
  int64_t t_ns() const { return static_cast<int64_t>(k_) * kStepNs; }
  bool initializing() const { return initializing_; }
  RunMode mode() const { return mode_; }

  /// The frame for this iteration, or nullptr when the port's schedule names none yet
  /// (lock-step) or nothing fresh arrived (async).
  template <class T>
  const T* get(InputHandle<T> h) const {
    return static_cast<const T*>(ports_.slots().at(h.index).current.get());
  }
  /// Async inputs with every_sample: the samples received since the last iteration, in
  /// arrival order.
  template <class T>
  std::vector<const T*> get_all(InputHandle<T> h) const {
    std::vector<const T*> v;
    for (const auto& p : ports_.slots().at(h.index).current_events) v.push_back(static_cast<const T*>(p.get()));
    return v;
  }
  /// [ns] the time base of sample stamps: simulated time in lock-step, the wall clock
  /// (CLOCK_REALTIME at the start of the iteration, from the executor) in async runs.
  int64_t stamp_now_ns() const { return mode_ == RunMode::Lockstep ? t_ns() : wall_stamp_ns_; }

  template <FramedMessage T>
  void publish(OutputHandle<T> h, T sample) {
    auto& base = *ports_.outputs().at(h.index);
    const Step step = initializing_ ? 0 : k_ + 1;
    if (!base.frames.contains(step)) {
      throw std::logic_error("component publishes " + base.topic + " at step " + std::to_string(step) +
                             ", which its declared schedule does not contain");
    }
    sample.header.producer_id = producer_id_;
    sample.header.step = step;
    sample.header.run_id = run_id_;
    sample.header.stamp_ns = stamp_for(step);
    if (base.key && message_key(sample) != *base.key)
      throw std::logic_error("component publishes " + base.topic + " key " + std::to_string(message_key(sample)) +
                             " on its output of key " + std::to_string(*base.key));
    auto& out = static_cast<Output<T>&>(base);
    if (initializing_ && mode_ == RunMode::Async) out.initial.push_back(sample);
    out.writer.write(sample);
    ++base.written[message_key(sample)];
  }

  // executor side
  void begin(Step k, bool initializing, int64_t wall_stamp_ns) {
    k_ = k;
    initializing_ = initializing;
    wall_stamp_ns_ = wall_stamp_ns;
  }

 private:
  int64_t stamp_for(Step step) const {
    return mode_ == RunMode::Lockstep ? static_cast<int64_t>(step) * kStepNs : wall_stamp_ns_;
  }
  PortSet& ports_;
  uint32_t producer_id_;
  uint64_t run_id_;
  RunMode mode_;
  Step k_ = 0;
  bool initializing_ = true;
  int64_t wall_stamp_ns_ = 0;
};

class Component {
 public:
  virtual ~Component() = default;
  /// Declares every input and output (called once, before initialize()).
  virtual void declare_ports(PortSet& ports) = 0;
  /// Publishes the step-0 frames from the configuration.
  virtual void initialize(StepIO& io) = 0;
  /// Computes iteration k -> k + 1 from the inputs the executor resolved for k.
  virtual void step(StepIO& io) = 0;
  /// 64-bit digest of the component's full state after the last initialize()/step().
  virtual uint64_t digest() const = 0;
  /// Values for the run's per-step CSV (name -> value), sampled by the executor when asked;
  /// empty by default.
  virtual void csv_columns(std::vector<std::pair<std::string, double>>& /*out*/) const {}
};

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentContext&)>;

/// Components registered by kind name; a deployment names them.
class ComponentRegistry {
 public:
  static ComponentRegistry& instance();
  void add(const std::string& kind, ComponentFactory factory);
  std::unique_ptr<Component> make(const ComponentContext& ctx) const;
  bool has(const std::string& kind) const { return factories_.count(kind) != 0; }
  std::vector<std::string> kinds() const;

 private:
  std::map<std::string, ComponentFactory> factories_;
};

/// Error in a run's configuration or protocol; the message names the culprit.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tandem::runtime
