// The membership protocol both executors share: who is in the run, where each member stands,
// and the tandem/progress stream that says so.
//
// Every roster member publishes Progress (keyed by component id): READY after initialize(),
// RUNNING with its last completed step and digest, DONE, or ABORT with a reason. Each process
// reads the others' Progress, so it knows every member's last completed step (the lock-step
// flow-control window), when a member went silent (lease), where it runs (host tag and pid, to
// probe a silent member on the same machine), and when the run starts and ends.
//
// What holds for every run mode:
//  - Progress of another run (run id) or of a non-member is ignored; a process's own members
//    are known first-hand and their samples coming back over DDS are ignored.
//  - An ABORT from anyone aborts this process too, with the sender's reason.
//  - A member silent for longer than the lease is reported to the executor, which decides
//    what silence means in its mode. The lease is the Progress profile's liveliness lease where
//    it has one (async: 1 s, MANUAL_BY_TOPIC, which DDS enforces as well), else kDefaultLease:
//    lock-step's profile has none, so that no reader pays DDS's per-sample lease bookkeeping
//    (qos/profiles.xml), and this protocol's arrival times are the crash detector.
//  - Every local member re-publishes its Progress every lease / 4 (heartbeat).
// What differs per mode is decided by the executor through MembershipEvents.
#pragma once
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "tandem/msg/messages.hpp"
#include "tandem/runtime/ports.hpp"
#include "tandem/runtime/run_result.hpp"

namespace tandem::runtime {

/// The bound of Progress.step_digests (idl/tandem_msgs.idl).
inline constexpr std::size_t kMaxStepDigests = 64;

/// Where a member runs, from its Progress: equal host tags see each other's pids.
struct Whereabouts {
  uint64_t host_tag = 0;
  int32_t pid = 0;
};

/// A member as this process knows it.
struct MemberRecord {
  MemberStatus status;  // as last heard (for local members: as last computed)
  std::chrono::steady_clock::time_point last_heard{};
  int64_t last_stamp_ns = 0;  // the header stamp of its last Progress
  Whereabouts where;
  bool local = false;
  bool lost = false;  // given up on (async): not waited for at the end, not checked for silence
};

/// A local member's Progress stream and what its heartbeats repeat.
struct LocalProgress {
  RosterMember member;
  transport::Writer<msg::Progress> writer;
  int64_t last_step = -1;  // last completed step (-1: ready)
  msg::ProgressState state = msg::ProgressState::PROGRESS_READY;
  uint64_t digest = 0;
  std::vector<uint64_t> unpublished_digests;  // lock-step: per-step digests since the last Progress
  std::string ready_reason;                   // the reason a READY carries (async start barrier)
};

/// How an executor's mode reacts to what the Progress stream shows.
class MembershipEvents {
 public:
  virtual ~MembershipEvents() = default;
  /// A remote member's last completed step went back from `from` to `to`.
  virtual void regressed(uint32_t id, int64_t from, int64_t to) = 0;
  /// A remote member's Progress arrived (its record is already updated); `was_lost` if it had
  /// been given up on.
  virtual void heard(uint32_t /*id*/, bool /*was_lost*/) {}
  /// A remote member, heard before and not done, has been silent for longer than the lease.
  virtual void silent(uint32_t id, std::chrono::nanoseconds silent_for) = 0;
  /// Appended to "aborted by X: reason" when another member aborts: what this process waited for.
  virtual std::string abort_context() { return {}; }
};

class Membership {
 public:
  using Clock = std::chrono::steady_clock;

  /// `wall_stamps`: Progress headers carry CLOCK_REALTIME (async) instead of step * dt.
  Membership(transport::Participant& participant, const QosResolver& qos, const std::vector<RosterMember>& roster,
             uint64_t run_id, bool wall_stamps, MembershipEvents& events);

  /// A local member's Progress writer (the reference stays valid). Kept in the order added.
  LocalProgress& add_local(const RosterMember& member);
  std::deque<LocalProgress>& locals() { return locals_; }

  /// Publishes `l` as it stands (state, last step, digest, the unpublished step digests, which
  /// it then clears) and records it as this process's knowledge of that member.
  void publish(LocalProgress& l, const std::string& reason = {});
  /// Records `l` without publishing (lock-step: own progress counts for the window at once).
  void note_local(const LocalProgress& l);
  /// Publishes every local member (a heartbeat, or a changed READY reason).
  void publish_all();
  void heartbeat_if_due();

  /// Takes every Progress sample (see the header comment for what it checks).
  void poll();
  /// Reports every remote member silent for longer than the lease (MembershipEvents::silent).
  void check_silence();
  /// "member heli1 (id 2) lost: no progress for 2.10 s (lease 2.00 s<process_state>) at step 812".
  std::string lost_text(uint32_t id, std::chrono::nanoseconds silent_for, const std::string& process_state) const;

  enum class Wait { Met, Aborted, TimedOut };
  /// Polls, heartbeats and waits for data until `until()` holds, the run aborts or `deadline`
  /// passes (the caller names what it waited for); with `watch_silence`, also checks silence.
  Wait wait_until(const std::function<bool()>& until, Clock::time_point deadline, bool watch_silence);
  /// The end barrier: every member DONE (or lost), then half a lease re-announcing DONE, so
  /// that the last DONE sample is not taken away unacknowledged by a process that left at once.
  void wait_all_done(std::chrono::milliseconds timeout);

  void abort(const std::string& why) {
    if (abort_reason_.empty()) abort_reason_ = why;
  }
  bool aborted() const { return !abort_reason_.empty(); }
  const std::string& abort_reason() const { return abort_reason_; }

  std::map<uint32_t, MemberRecord>& members() { return members_; }
  const std::map<uint32_t, MemberRecord>& members() const { return members_; }
  MemberRecord& member(uint32_t id) { return members_.at(id); }
  bool has(uint32_t id) const { return members_.count(id) != 0; }
  /// "heli1 (id 2)"; "component 9" for a non-member.
  std::string name(uint32_t id) const;
  /// The names of the members for which `pred` holds, comma-separated, in id order.
  std::string names_where(const std::function<bool(const MemberRecord&)>& pred) const;
  /// Whether every member satisfies pred (a template: the window check calls it every step).
  template <class Pred>
  bool all(const Pred& pred) const {
    for (const MemberRecord* m : member_list_)
      if (!pred(*m)) return false;
    return true;
  }
  std::chrono::nanoseconds lease() const { return lease_; }
  /// The lease of a run whose Progress topic has this profile (see the header comment); the
  /// launcher times its supervision with it.
  static std::chrono::nanoseconds lease_of(const transport::QosProfile& progress_profile);
  const Whereabouts& here() const { return here_; }
  transport::Notifier& notifier() { return participant_.notifier(); }

  /// Every member as last heard, in roster order, and the digest over their last digests.
  std::vector<MemberStatus> statuses() const;
  uint64_t final_digest() const;

 private:
  void take(const msg::Progress& p);

  transport::Participant& participant_;
  QosResolver qos_;
  std::vector<RosterMember> roster_;
  uint64_t run_id_;
  bool wall_stamps_;
  MembershipEvents& events_;
  transport::Reader<msg::Progress> reader_;
  std::map<uint32_t, MemberRecord> members_;
  std::vector<const MemberRecord*> member_list_;  // members_ in id order (map nodes stay put)
  std::deque<LocalProgress> locals_;  // stable references
  const Whereabouts here_;
  static constexpr std::chrono::seconds kDefaultLease{2};
  std::chrono::nanoseconds lease_;
  Clock::time_point last_heartbeat_{};
  std::string abort_reason_;
};

}  // namespace tandem::runtime
