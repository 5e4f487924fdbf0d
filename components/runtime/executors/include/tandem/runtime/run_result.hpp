// What a run ends with, as an executor returns it: the named outcome, every member as last
// heard, the digest over all of them, and what each mode watches (lock-step: members late but
// alive; async: start-up, losses and rejoins, stale inputs).
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tandem/msg/messages.hpp"

namespace tandem::runtime {

struct RosterMember {
  uint32_t component_id = 0;
  std::string name;  // instance name, e.g. "heli1"
  std::string kind;  // registered kind, e.g. "helicopter"
};

/// Whether a member of `roster` is of a kind that idl/topics.json names as a writer of `topic`
/// (false for a topic the table does not have or whose writers it does not name).
bool roster_writes(const std::vector<RosterMember>& roster, const std::string& topic);

enum class RunStatus {
  Done,     // every member completed every step
  Aborted,  // a member, the protocol or a timeout ended the run; RunResult::message names why
};

struct MemberStatus {
  RosterMember member;
  int64_t last_completed_step = -2;  // -2 = never heard, -1 = ready
  msg::ProgressState state = msg::ProgressState::PROGRESS_READY;
  uint64_t digest = 0;
  std::string reason;
  bool heard = false;
};

/// What one input of a local component saw (filled in both modes; async runs act on it).
struct InputStats {
  std::string component, topic;
  std::optional<uint32_t> key;
  uint64_t stale_total = 0;             // async: iterations at which the latest frame was older than its max age
  int32_t deadline_missed_total = 0;    // DDS requested-deadline misses of the topic's reader
  int32_t samples_rejected_total = 0;   // samples the reader rejected (resource limits)
  int32_t samples_lost_total = 0;
};

/// Async start-up, measured from this process's first iteration.
struct StartupReport {
  std::map<uint32_t, double> held_s;           // local members: how long each held its initial state
  std::optional<double> all_running_after_s;   // every roster member seen stepping (none: never)
  int64_t t0_realtime_ns = 0;                  // CLOCK_REALTIME at this process's simulated t = 0
};

/// Samples the components of this process wrote, per (topic, instance key).
using WrittenCounts = std::map<std::pair<std::string, uint32_t>, uint64_t>;

/// What a component said at the end of the run (Component::end_run).
struct EndReport {
  std::vector<std::string> log;        // lines for the process's log, in order
  std::optional<std::string> failure;  // the component's own check failed: the run fails (exit 2)
};

struct ComponentEndReport {
  std::string component;  // instance name
  EndReport report;
};

struct RunResult {
  RunStatus status = RunStatus::Done;
  std::string message;         // Aborted: why, naming the culprit
  double wall_s = 0;
  double realtime_factor = 0;  // simulated / wall time of the stepping phase
  std::vector<MemberStatus> members;  // as last heard, in roster order
  /// Digest over every member's last digest, in roster order (equal across placements).
  uint64_t final_digest = 0;
  std::vector<InputStats> inputs;  // every input slot of the local components
  WrittenCounts written;           // what the local components' outputs wrote (a recorder's check)
  /// Lock-step: members that went silent past the lease but whose process was alive (waited for).
  std::vector<std::string> late_members;
  /// Async: members lost, restarted and rejoined, and a late join, in the order they happened.
  std::vector<std::string> membership_changes;
  StartupReport startup;  // async
  /// What each local component reported at the end, in the order they were added.
  std::vector<ComponentEndReport> end_reports;

  /// The process exit code of the run: 0 done, 2 aborted.
  int exit_code() const { return status == RunStatus::Done ? 0 : 2; }
};

}  // namespace tandem::runtime
