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
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tandem/msg/messages.hpp"
#include "tandem/runtime/ports.hpp"
#include "tandem/runtime/run_result.hpp"
#include "tandem/runtime/schedule.hpp"

namespace tandem::runtime {

/// Where and how the hosting process runs: for components that report on the run (the
/// recorder's metadata, the monitor's summary). The host fills it from its run plan.
struct HostInfo {
  std::string run_dir;          // runs/<name>/: the run's files
  std::string vendor;           // "cyclonedds", "fastdds", "local"
  std::string vendor_version;   // "Cyclone DDS 0.10.2"
  uint32_t domain_id = 0;
  std::string deployment;       // the deployment's name
  std::string deployment_file;
  std::string process;          // this process's name in the deployment
  std::string scenario;         // the scenario's name
  std::string scenario_file;
  uint64_t run_id = 0;
  std::string qos_file;         // the QoS profiles in force ("qos/profiles.xml (embedded)")
  uint64_t qos_hash = 0;        // hash64 of that file's text
};

/// What a component is built from.
struct ComponentContext {
  std::string name;
  std::string kind;
  uint32_t component_id = 0;
  nlohmann::json scenario;  // the effective scenario (defaults plus overrides), validated by the host
  nlohmann::json settings;  // this instance's settings from the deployment, e.g. {"vehicle_id": 1}
  std::vector<RosterMember> roster;
  RunMode mode = RunMode::Lockstep;
  uint64_t seed = 0;        // derived from the run seed and the component id
  HostInfo host;
};

/// What a component is told once the run has ended (Component::end_run).
struct RunEnd {
  const RunResult& result;      // status, members, inputs, written; end_reports not yet filled
  bool whole_run_here = false;  // every roster member ran in this process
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
    return static_cast<const T*>(current_.at(h.index).get());
  }
  /// Async inputs with every_sample: the samples received since the last iteration, in
  /// arrival order.
  template <class T>
  std::vector<const T*> get_all(InputHandle<T> h) const {
    std::vector<const T*> v;
    for (const auto& p : current_events_.at(h.index)) v.push_back(static_cast<const T*>(p.get()));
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

  // ---- executor side ----
  void begin(Step k, bool initializing, int64_t wall_stamp_ns) {
    k_ = k;
    initializing_ = initializing;
    wall_stamp_ns_ = wall_stamp_ns;
  }
  /// Sizes the per-input hand-over to the declared inputs (after declare_ports()).
  void bind_inputs() {
    current_.assign(ports_.inputs().size(), nullptr);
    current_events_.assign(ports_.inputs().size(), {});
  }
  /// What get() returns for input `i` this iteration (nullptr: none). Holding it keeps a pooled
  /// frame from being reused while the component reads it.
  std::shared_ptr<const void>& current(std::size_t i) { return current_.at(i); }
  /// What get_all() returns for input `i` this iteration.
  std::vector<std::shared_ptr<const void>>& current_events(std::size_t i) { return current_events_.at(i); }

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
  std::vector<std::shared_ptr<const void>> current_;
  std::vector<std::vector<std::shared_ptr<const void>>> current_events_;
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
  /// Called once by the executor after the run ended (done or aborted), before the process
  /// reports: a component that writes files of the run closes them here and says what it found.
  /// An aborted run must end within the Progress lease, so the hook must not wait long then.
  virtual EndReport end_run(const RunEnd& /*end*/) { return {}; }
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
