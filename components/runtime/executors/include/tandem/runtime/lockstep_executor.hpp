// The lock-step executor: deterministic runs on integer 1 ms steps, whatever the placement,
// the vendor or the timing.
//
// The loop, for the components of this process (dds-runtime.md B.1):
//
//   wait until every member was heard (READY)              start barrier; start_timeout
//   while a local component has steps left:
//     take Progress                                          members' last completed steps
//     for each local component c, in the order added:
//       file the received frames into c's inputs             duplicate / regressed / off-schedule
//                                                            frame: protocol error, abort
//       while c.k < steps and the window is open at c.k     no member behind c.k - 1 - W
//             and every input has its wait-rule frame:       (component.hpp: the exact frame,
//         hand c the frames of iteration c.k                  never "the latest")
//         c.step(); digest; c.k += 1
//         every P steps: publish Progress with the P digests
//     if nothing stepped:
//       publish the unpublished steps after kProgressIdle    so the window sees true steps
//       a member silent past the lease: on this machine and its process alive, wait for it
//         (reported once as late); otherwise abort naming it
//       nothing stepped for stall_timeout: abort naming what each component waits for
//       wait for data
//   publish DONE; wait until every member is DONE           end barrier; done_timeout
//
// Timing decides only when a Progress sample goes out and how long the run takes, never what a
// component computes.
#pragma once
#include <map>
#include <vector>

#include "tandem/runtime/executor.hpp"
#include "tandem/runtime/frame_buffer.hpp"

namespace tandem::runtime {

class LockstepExecutor final : public Executor {
 public:
  /// A member that has waited this long publishes the steps it completed since its last
  /// Progress: whoever waits for it in the window then sees its true step.
  static constexpr std::chrono::milliseconds kProgressIdle{2};

  /// Throws RunError if options.progress_every_steps is outside [1, kMaxStepDigests].
  LockstepExecutor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
                   RunOptions options);

 private:
  /// A lock-step input: the frames received and not yet consumed.
  struct Input {
    FrameBuffer buffered;
    Step floor = 0;  // frames below this step were consumed or skipped: one arriving now is a regression
  };

  double run_steps(Clock::time_point t0) override;
  void bind(std::size_t hosted) override;
  void file(std::size_t hosted, std::size_t input, const ReceivedFrame& f) override;
  void fill_result(RunResult& r) const override;

  // MembershipEvents
  void regressed(uint32_t id, int64_t from, int64_t to) override;
  void heard(uint32_t id, bool was_lost) override;
  void silent(uint32_t id, std::chrono::nanoseconds silent_for) override;
  std::string abort_context() override;

  /// Steps `h` as far as its inputs and the window allow; true if it stepped at all.
  bool step_while_ready(std::size_t hosted);
  /// The wait rule for iteration k. Fills `missing` with what is not there yet.
  bool inputs_ready(std::size_t hosted, Step k, std::string* missing);
  /// Hands the component the frames of iteration k and drops those no later iteration needs.
  void resolve_inputs(std::size_t hosted, Step k);
  /// Flow control: nobody starts iteration k before every member has completed k - 1 - W.
  bool window_open(Step k) const;
  /// Publishes, for every local member, the steps completed since its last Progress.
  void publish_unpublished();
  bool has_unpublished() const;
  /// " NAME at step K waits for WHAT;" for every local component not done.
  std::string local_waits();

  std::vector<std::vector<Input>> inputs_;  // [hosted][input]
  std::map<uint32_t, bool> reported_late_;  // "silent but alive" said once per silence
  std::vector<std::string> late_members_;
};

}  // namespace tandem::runtime
