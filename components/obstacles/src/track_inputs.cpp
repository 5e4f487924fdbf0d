#include "tandem/shells/track_inputs.hpp"

#include "tandem/runtime/msg_eigen.hpp"

namespace tandem::shells {

using runtime::to_eigen;

controller::TrackObservation observation(const msg::ObstacleTrack& t) {
  controller::TrackObservation o;
  o.source_id = t.source_id;
  o.track_id = t.track_id;
  o.p_world_m = to_eigen(t.p_world_m);
  o.v_world_m_s = to_eigen(t.v_world_m_s);
  o.extent_m = to_eigen(t.extent_m);
  o.stamp_ns = t.stamp_ns;
  o.valid_from_ns = t.valid_from_ns;
  o.valid_until_ns = t.valid_until_ns;
  o.varsigma = t.varsigma;
  return o;
}

/// The track fusion of a scenario's declared sources (the controller's and the monitor's).
/// Async runs allow 100 ms of clock skew between processes and hosts; lock-step none.
controller::TrackFusion make_track_fusion(const scenario::Scenario& s, runtime::RunMode mode) {
  std::vector<controller::TrackSourceRule> rules;
  for (const auto& src : s.obstacles) rules.push_back({.source_id = src.source_id});
  for (const auto& src : s.external_sources) {
    rules.push_back({.source_id = src.source_id,
                     .wall_clock = mode == runtime::RunMode::Async,
                     .max_age_ns = src.max_age_ns,
                     .bounds = src.bounds});
  }
  return controller::TrackFusion(std::move(rules), mode == runtime::RunMode::Async ? 100'000'000 : 0);
}

std::vector<uint32_t> played_external_sources(const scenario::Scenario& s, const std::vector<runtime::RosterMember>& roster) {
  std::vector<uint32_t> ids;
  for (const auto& src : s.external_sources)
    for (const auto& m : roster)
      if (m.kind == "track_player" && m.name == "tracks-" + std::to_string(src.source_id)) ids.push_back(src.source_id);
  return ids;
}

void ingest_track_sets(controller::TrackFusion& fusion, const std::vector<const msg::ObstacleTrackSet*>& sets,
                       int64_t run_now_ns, int64_t wall_now_ns, std::vector<controller::TrackObservation>& scratch) {
  for (const auto* set : sets) {
    scratch.clear();
    for (const auto& t : set->tracks) scratch.push_back(observation(t));
    fusion.accept_set(set->source_id, scratch, run_now_ns, wall_now_ns);
  }
}

void ingest_single_tracks(controller::TrackFusion& fusion, const std::vector<const msg::ObstacleTrack*>& tracks,
                          int64_t run_now_ns, int64_t wall_now_ns) {
  for (const auto* t : tracks) fusion.accept_single(observation(*t), run_now_ns, wall_now_ns);
}

}  // namespace tandem::shells
