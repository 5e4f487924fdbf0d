// The ports of a component: handles, input options, the topic readers and writers behind
// them, and the PortSet a component declares them on. Components use only the handles, the
// options and PortSet::input()/output()/tap(); the rest is the executors' machinery.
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

/// The frame schedule of a topic's stream at its rate in the topic table (idl/topics.json
/// rate_hz), from step `offset`: the one source of every periodic stream's rate. A topic of
/// rate 0 (on event or once) has no periodic schedule and is a logic error here.
inline Schedule table_schedule(const std::string& topic, Step offset = 0) {
  const transport::TopicInfo* t = transport::default_topic_table().find(topic);
  if (!t) throw std::logic_error("table_schedule: " + topic + " is not in idl/topics.json");
  if (t->rate_hz == 0) throw std::logic_error("table_schedule: " + topic + " has no periodic rate in idl/topics.json");
  return Schedule::at_rate(static_cast<uint32_t>(t->rate_hz), offset);
}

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

/// An input as the component declared it. Each executor keeps its own per-input state beside
/// these (lock-step: buffered frames by step; async: the latest frame and its age).
struct InputDecl {
  std::string topic;
  InputOptions options;
  int64_t max_age_ns = 0;  // async: an older latest frame counts as missing
  /// "tandem/vehicle_state key 2" (for messages).
  std::string name() const { return topic + (options.key ? " key " + std::to_string(*options.key) : ""); }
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
    inputs_.push_back({topic, options,
                       options.external ? transport::kInfiniteNs : options.max_age_ns.value_or(profile.deadline_ns)});
    return InputHandle<T>{inputs_.size() - 1};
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

  /// A writer or reader outside the run's ports, made on the participant of the ports: the
  /// executor neither schedules, waits for, stamps nor counts it. For a bridge to another graph:
  /// its topics under a foreign type name (transport::TopicSpec::foreign_type_name; a ROS 2
  /// bridge's rt/tandem/...), and what it writes into the run as an outside source would.
  std::unique_ptr<transport::ErasedWriter> outside_writer(const transport::TopicSpec& spec, const transport::TypeOps& ops,
                                                          const transport::QosProfile& qos) {
    return participant_.create_writer_erased(spec, ops, qos);
  }
  std::unique_ptr<transport::ErasedReader> outside_reader(const transport::TopicSpec& spec, const transport::TypeOps& ops,
                                                          const transport::QosProfile& qos) {
    return participant_.create_reader_erased(spec, ops, qos);
  }

  RunMode mode() const { return mode_; }
  /// Signalled when any reader of the participant has data (for a component that drains its
  /// taps after the run, the recorder's finish()).
  transport::Notifier& participant_notifier() { return participant_.notifier(); }
  /// The declared inputs, in declaration order (an InputHandle's index).
  const std::vector<InputDecl>& inputs() const { return inputs_; }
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
  std::vector<InputDecl> inputs_;
  std::vector<std::unique_ptr<OutputBase>> outputs_;
};

}  // namespace tandem::runtime
