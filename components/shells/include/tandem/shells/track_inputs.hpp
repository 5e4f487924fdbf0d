// Obstacle tracks at a shell's ports: the inputs the controller and the monitor share. One
// TrackInputs declares the obstacle-track ports on a PortSet and feeds what they receive into one
// controller::TrackFusion, from every source the scenario declares, scripted or external.
//
// Lock-step: one tandem/obstacle_tracks input per source, in ascending source_id: each scripted
//   source at its own rate, each external source a roster member plays (a track_player named
//   "tracks-<id>") at the topic table's rate; live external sources are not read.
// Async: both obstacle topics whole, every sample, from anyone (tandem/obstacle_tracks sets and
//   tandem/obstacle_track single updates), without run id or lock-step headers: an outside
//   source cannot know them. The fusion judges live sources on the wall clock and allows 100 ms
//   of clock skew between processes and hosts.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "tandem/controller/track_fusion.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::shells {

class TrackInputs {
 public:
  TrackInputs(const std::vector<scenario::ObstacleSource>& scripted, const std::vector<scenario::ExternalSource>& external,
              runtime::RunMode mode, const std::vector<runtime::RosterMember>& roster);

  /// Declares the inputs; in lock-step the executor hands their frames at the iterations of
  /// `needed_at` (the consumer's own ticks).
  void declare(runtime::PortSet& ports, runtime::Schedule needed_at);
  /// Async runs: fuses every sample received since the last iteration. Call at every iteration,
  /// ticks or not; does nothing in lock-step.
  void take_arrivals(const runtime::StepIO& io);
  /// Lock-step: fuses each source's frame of this iteration (one of `needed_at`); does nothing in
  /// async runs.
  void take_frames(const runtime::StepIO& io);

  controller::TrackFusion& fusion() { return fusion_; }
  const controller::TrackFusion& fusion() const { return fusion_; }

 private:
  void accept_sets(const std::vector<const msg::ObstacleTrackSet*>& sets, int64_t run_now_ns, int64_t wall_now_ns);

  controller::TrackFusion fusion_;
  std::vector<std::pair<uint32_t, uint32_t>> source_rates_;           // lock-step: (source_id, rate_hz), ascending
  std::vector<runtime::InputHandle<msg::ObstacleTrackSet>> sources_;  // lock-step: one per source, same order
  runtime::InputHandle<msg::ObstacleTrackSet> all_sets_;              // async: every set, from anyone
  runtime::InputHandle<msg::ObstacleTrack> all_singles_;              // async: every single update
  std::vector<controller::TrackObservation> scratch_;
};

}  // namespace tandem::shells
