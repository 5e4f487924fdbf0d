// Obstacle tracks at the shells' ports: what the controller and the monitor share to read
// tandem/obstacle_tracks (sets) and tandem/obstacle_track (single updates) from every source
// the scenario declares, scripted or external, into one controller::TrackFusion.
#pragma once
#include <cstdint>
#include <vector>

#include "tandem/controller/track_fusion.hpp"
#include "tandem/runtime/component.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::shells {

/// Rate of the sets a track player publishes in lock-step (the controller's rate).
inline constexpr uint32_t kTrackPlayerRateHz = 60;

/// The fusion of a scenario's declared sources. Async runs take live external sources on the
/// wall clock and allow 100 ms of clock skew between processes and hosts; lock-step none.
controller::TrackFusion make_track_fusion(const scenario::Scenario& s, runtime::RunMode mode);
/// External sources that a roster member plays in lock-step: a track_player named "tracks-<id>".
std::vector<uint32_t> played_external_sources(const scenario::Scenario& s, const std::vector<runtime::RosterMember>& roster);

controller::TrackObservation observation(const msg::ObstacleTrack& t);
void ingest_track_sets(controller::TrackFusion& fusion, const std::vector<const msg::ObstacleTrackSet*>& sets,
                       int64_t run_now_ns, int64_t wall_now_ns, std::vector<controller::TrackObservation>& scratch);
void ingest_single_tracks(controller::TrackFusion& fusion, const std::vector<const msg::ObstacleTrack*>& tracks,
                          int64_t run_now_ns, int64_t wall_now_ns);

}  // namespace tandem::shells
