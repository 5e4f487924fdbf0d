// The asynchronous executor: the same components paced by the wall clock (times a real-time
// factor), as they would run on the vehicles. Inputs are the latest frames not older than their
// maximum age; a run fails safe (a consumer of a stale stream holds) instead of aborting.
//
// The loop, for the components of this process (dds-runtime.md B.2):
//
//   wait until every member was heard; then READY says   start barrier: a member that heard
//     "heard every member"; wait until every member says   the others late would otherwise
//     so (or runs already)                                 join under way and skip steps
//   k0 = 0, or the run's current step for a late joiner   from the others' Progress and stamps
//   for k = k0 .. steps - 1, at wall time k * dt / rtf:
//     take Progress; a member silent past the lease is    it may rejoin (restarted members
//       lost (reported; the run goes on)                   start from READY again)
//     for each local component c, in the order added:
//       file the received frames                           newest step wins; external: newest
//                                                          arrival; every_sample: all of them
//       c holds its initial state (re-publishing its       until a frame of every input of its
//         step-0 frames every 5 ms) ...                    own has arrived (start_timeout)
//       ... then: hand c the latest fresh frame of each input (stale: none, counted), c.step()
//     publish Progress at kProgressRateHz (liveliness and the latest digest)
//   publish DONE; wait until every member is DONE or lost  end barrier; done_timeout
#pragma once
#include <map>
#include <optional>
#include <vector>

#include "tandem/runtime/executor.hpp"

namespace tandem::runtime {

class AsyncExecutor final : public Executor {
 public:
  /// Progress rate of a stepping member: the others learn its liveliness and digest from it.
  static constexpr uint32_t kProgressRateHz = 10;
  /// The reason of a READY Progress whose process heard every member (the start barrier).
  static constexpr const char* kHeardEveryMember = "heard every member";

  AsyncExecutor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
                RunOptions options);

 private:
  /// An async input: the latest frame (or, with every_sample, all frames) since the last iteration.
  struct Input {
    std::optional<ReceivedFrame> latest;
    std::vector<std::shared_ptr<const void>> events;  // every_sample: received since the last iteration
    uint64_t stale_total = 0;                         // iterations at which the latest frame was too old
  };
  /// A local component's start-up: it holds its initial state until its inputs arrived.
  struct Startup {
    bool started = false;
    Clock::time_point last_republish{};
  };

  double run_steps(Clock::time_point t0) override;
  void bind(std::size_t hosted) override;
  void file(std::size_t hosted, std::size_t input, const ReceivedFrame& f) override;
  bool takes_foreign_samples(const InputDecl& d) const override { return d.options.external; }
  uint64_t stale_total(std::size_t hosted, std::size_t input) const override {
    return inputs_[hosted][input].stale_total;
  }
  void fill_result(RunResult& r) const override;

  // MembershipEvents
  void regressed(uint32_t id, int64_t from, int64_t to) override;
  void heard(uint32_t id, bool was_lost) override;
  void silent(uint32_t id, std::chrono::nanoseconds silent_for) override;

  /// The start barrier (see the loop above); false if the run aborted.
  bool wait_all_heard_everyone(Clock::time_point t0);
  /// The other processes' members still READY without kHeardEveryMember.
  std::string not_yet_heard_everyone() const;
  /// The step a process joining a run under way starts at: the others' last Progress plus
  /// the time since its stamp (0 for a run that has not started).
  Step join_step() const;
  /// Steps `hosted` at iteration k, or keeps it holding; false while it holds.
  void step_or_hold(std::size_t hosted, Step k, Clock::time_point t_start);
  /// Async start-up: a component acts only on inputs it has received. Until a frame of every
  /// input of tandem's own (external sources may never publish) has arrived, it holds its
  /// initial state: a default value in place of a missing one (a hook at the origin) would
  /// fling the vehicles.
  bool all_inputs_arrived(std::size_t hosted, std::string* missing) const;
  void resolve_inputs(std::size_t hosted);
  void note_running(uint32_t id);

  std::vector<std::vector<Input>> inputs_;  // [hosted][input]
  std::vector<Startup> startup_;            // [hosted]
  bool heard_every_member_ = false;
  std::optional<Clock::time_point> t_steps_;  // when this process's stepping began
  std::map<uint32_t, double> first_running_s_;  // when each member was first seen stepping, from t_steps_
  std::map<uint32_t, double> held_s_;           // local members: how long each held its initial state
  int64_t t0_realtime_ns_ = 0;
  std::vector<std::string> membership_changes_;
};

}  // namespace tandem::runtime
