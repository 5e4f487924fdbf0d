// The executors: they own time and data for the components hosted in one process.
//
// Lock-step (RunMode::Lockstep): integer 1 ms steps; a component computes iteration k only when
// it holds, for every input, the exact frame the wait rule names (component.hpp); Progress
// samples carry per-step digests (batched, RunOptions::progress_every_steps) and drive the
// flow-control window; a READY barrier precedes
// step 0; a member that goes silent for longer than the Progress lease (on the same machine:
// and whose process has ended or is stopped; a live one is waited for up to the stall
// timeout), a duplicate or regressed frame, an ABORT from anyone, or a stall aborts the run with a message naming the
// culprit. The numbers never depend on timing, placement or vendor.
//
// Asynchronous (RunMode::Async): the same components paced by the wall clock (times a
// real-time factor); inputs are the latest frames not older than their maximum age.
//
// One executor runs every local component of a process in one thread, in a fixed order, so
// a single-process run needs no locks and stays deterministic.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/runtime/component.hpp"

namespace tandem::runtime {

struct RunOptions {
  RunMode mode = RunMode::Lockstep;
  uint64_t steps = 0;        // iterations to run (the run covers t = 0 .. steps * 1 ms)
  uint64_t run_id = 0;
  uint32_t window_steps = 16;  // W: nobody runs more than W steps ahead of the slowest member
  /// P (1..64): a lock-step member publishes Progress every P completed steps (with the P
  /// digests), and sooner when it has waited kProgressIdle. One sample per member and step
  /// was most of the traffic of a one-process-per-component run. The numbers do not depend
  /// on P; only how closely the window tracks the slowest member does.
  uint32_t progress_every_steps = 8;
  std::chrono::milliseconds stall_timeout{10'000};
  std::chrono::milliseconds start_timeout{60'000};
  std::chrono::milliseconds done_timeout{30'000};
  double realtime_factor = 1.0;  // async pacing: simulated seconds per wall second
  /// Called after every completed iteration of every local component (lock-step digests).
  std::function<void(uint32_t component_id, Step k, uint64_t digest)> on_digest;
  /// Called about twice a second with the slowest local step, for progress display.
  std::function<void(Step done_steps, uint64_t total_steps, double wall_s)> on_progress;
};

struct MemberStatus {
  RosterMember member;
  int64_t last_completed_step = -2;  // -2 = never heard, -1 = ready
  msg::ProgressState state = msg::ProgressState::PROGRESS_READY;
  uint64_t digest = 0;
  std::string reason;
  bool heard = false;
};

/// What one input of a local component saw (async failsafes; also filled in lock-step).
struct InputStats {
  std::string component, topic;
  std::optional<uint32_t> key;
  uint64_t stale_total = 0;             // iterations at which the latest frame was older than its max age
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

struct RunResult {
  int exit_code = 0;       // 0 done; 2 aborted
  std::string message;     // why it aborted, naming the culprit
  double wall_s = 0;
  double realtime_factor = 0;  // simulated / wall time of the stepping phase
  std::vector<MemberStatus> members;  // as last heard, in roster order
  /// Digest over every member's last digest, in roster order (equal across placements).
  uint64_t final_digest = 0;
  StartupReport startup;                 // async runs
  std::vector<InputStats> inputs;        // every input slot of the local components
  std::vector<std::string> events;       // async: members lost and rejoined; lock-step: late but alive members
};

class Executor {
 public:
  Executor(transport::Participant& participant, QosResolver qos, std::vector<RosterMember> roster,
           RunOptions options);
  ~Executor();

  /// Hosts one roster member in this process. Components are stepped in the order added.
  void add(const RosterMember& member, std::unique_ptr<Component> component);
  /// The hosted component with this id (for the app layer to read results after the run).
  Component* component(uint32_t component_id);
  /// Its ports (after the run: what each output wrote, per key).
  const PortSet* ports(uint32_t component_id) const;

  RunResult run();

 private:
  struct Local;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::runtime
