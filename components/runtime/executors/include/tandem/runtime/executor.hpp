// The executors: they own time and data for the components hosted in one process.
//
// One executor per run mode, both over the same membership protocol (membership.hpp):
//  - LockstepExecutor (lockstep_executor.hpp): integer 1 ms steps; a component computes
//    iteration k only when it holds, for every input, the exact frame the wait rule names
//    (component.hpp). The numbers never depend on timing, placement or vendor.
//  - AsyncExecutor (async_executor.hpp): the same components paced by the wall clock (times a
//    real-time factor); an input is the latest frame not older than its maximum age.
//
// An executor runs every local component of a process in one thread, in the order added, so a
// single-process run needs no locks and stays deterministic. The life of a run, in both modes:
//
//   for each component: declare_ports()                 (every DDS entity exists first)
//   for each component: initialize(); publish READY     (step-0 frames are out before anyone waits)
//   wait until the members may start                    (mode: the start barrier)
//   step the components                                 (mode: the loop, in its own header)
//   publish DONE; wait until every member is DONE       (the end barrier), or ABORT with a reason
//   for each component: end_run()                       (files closed, reports collected)
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "tandem/runtime/component.hpp"
#include "tandem/runtime/membership.hpp"
#include "tandem/runtime/run_result.hpp"

namespace tandem::runtime {

struct RunOptions {
  RunMode mode = RunMode::Lockstep;
  uint64_t steps = 0;   // iterations to run (the run covers t = 0 .. steps * 1 ms)
  uint64_t run_id = 0;  // every process of one run shares it; other runs' samples are ignored
  std::chrono::milliseconds start_timeout{60'000};
  std::chrono::milliseconds done_timeout{30'000};
  /// Called about twice a second with the slowest local step, for progress display.
  std::function<void(Step done_steps, uint64_t total_steps, double wall_s)> on_progress;

  // ---- lock-step ----
  /// W: nobody runs more than W steps ahead of the slowest member. W + max(latency_steps) + 1
  /// must not exceed the frames' history depth (qos/profiles.xml Frame: 64), or a reliable
  /// KEEP_LAST history could overwrite a frame still needed.
  uint32_t window_steps = 32;
  /// P (1..kMaxStepDigests): a member publishes Progress every P completed steps (with the P
  /// digests), and sooner when it has waited LockstepExecutor::kProgressIdle. The numbers do
  /// not depend on P; only how closely the window tracks the slowest member does.
  uint32_t progress_every_steps = 24;
  std::chrono::milliseconds stall_timeout{10'000};
  /// Called after every completed iteration of every local component (per-step digests).
  std::function<void(uint32_t component_id, Step k, uint64_t digest)> on_digest;

  // ---- async ----
  double realtime_factor = 1.0;  // simulated seconds per wall second
};

/// What the two executors share: the hosted components, the membership protocol, the run's
/// start (initialize, READY) and its end (the result, the end-of-run hooks, ABORT).
class Executor : protected MembershipEvents {
 public:
  ~Executor() override;
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Hosts one roster member in this process. Components are stepped in the order added.
  void add(const RosterMember& member, std::unique_ptr<Component> component);
  /// Runs to the end (or the abort) and calls every component's end_run().
  RunResult run();

 protected:
  using Clock = std::chrono::steady_clock;

  /// One hosted component with its ports and its Progress stream.
  struct Hosted {
    std::unique_ptr<Component> component;
    std::unique_ptr<PortSet> ports;
    std::unique_ptr<StepIO> io;
    LocalProgress* progress = nullptr;  // owned by the membership
    Step next_k = 0;                    // the iteration it computes next
    bool done = false;
    /// Per entry of ports->topic_inputs(), the inputs (indices into ports->inputs()) on that
    /// topic: poll_inputs() files a frame without comparing topic names.
    std::vector<std::vector<std::size_t>> inputs_of_topic;
    std::size_t inputs_indexed = 0;  // ports->inputs().size() when inputs_of_topic was built
    const RosterMember& member() const { return progress->member; }
  };

  Executor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster, RunOptions options);

  /// The mode's part of run(): from after initialize() to the end barrier. Returns the wall
  /// time of the stepping phase [s] (0 if it never started). `t0`: when run() began.
  virtual double run_steps(Clock::time_point t0) = 0;
  /// Called once per hosted component (index into hosted_), after declare_ports(): the
  /// mode's own state of its inputs.
  virtual void bind(std::size_t hosted) = 0;
  /// Files a received frame into input `input` of hosted component `hosted`.
  virtual void file(std::size_t hosted, std::size_t input, const ReceivedFrame& f) = 0;
  /// Whether input `decl` takes samples without this run's id (async: external sources).
  virtual bool takes_foreign_samples(const InputDecl& /*decl*/) const { return false; }
  /// The mode's figures in the result (lock-step: late members; async: start-up and changes).
  virtual void fill_result(RunResult& r) const = 0;
  /// Async: iterations at which input `input` of hosted component `hosted` was stale.
  virtual uint64_t stale_total(std::size_t /*hosted*/, std::size_t /*input*/) const { return 0; }

  /// Takes every received sample of hosted component `hosted`'s readers, in declaration order,
  /// and files it into each input it belongs to (topic, key, run id).
  void poll_inputs(std::size_t hosted);
  /// Computes iteration h.next_k of `h`, records its digest and advances it; publishes its
  /// Progress when `publish_due(h, first)` says so (first: its first iteration).
  void step(Hosted& h, int64_t wall_stamp_ns, const std::function<bool(Hosted&, bool first)>& publish_due);
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }
  Step slowest_local() const;

  transport::Participant& participant_;
  QosResolver qos_;
  std::vector<RosterMember> roster_;
  RunOptions opt_;
  Membership membership_;
  std::vector<Hosted> hosted_;

 private:
  RunResult finish(Clock::time_point t0, double step_wall_s);
};

/// The executor of `options.mode`.
std::unique_ptr<Executor> make_executor(transport::Participant& participant, QosResolver qos,
                                        std::vector<RosterMember> roster, RunOptions options);

}  // namespace tandem::runtime
