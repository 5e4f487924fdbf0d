#include "tandem/shells/track_inputs.hpp"

#include <algorithm>
#include <string>

#include "tandem/runtime/msg_eigen.hpp"

namespace tandem::shells {

namespace {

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

controller::TrackFusion make_fusion(const std::vector<scenario::ObstacleSource>& scripted,
                                    const std::vector<scenario::ExternalSource>& external, runtime::RunMode mode) {
  std::vector<controller::TrackSourceRule> rules;
  for (const auto& src : scripted) rules.push_back({.source_id = src.source_id});
  for (const auto& src : external) {
    rules.push_back({.source_id = src.source_id,
                     .wall_clock = mode == runtime::RunMode::Async,
                     .max_age_ns = src.max_age_ns,
                     .bounds = src.bounds});
  }
  return controller::TrackFusion(std::move(rules), mode == runtime::RunMode::Async ? 100'000'000 : 0);
}

}  // namespace

TrackInputs::TrackInputs(const std::vector<scenario::ObstacleSource>& scripted,
                         const std::vector<scenario::ExternalSource>& external, runtime::RunMode mode,
                         const std::vector<runtime::RosterMember>& roster)
    : fusion_(make_fusion(scripted, external, mode)) {
  // A track player publishes its sets at the topic table's rate of tandem/obstacle_tracks.
  const uint32_t played_rate_hz = runtime::table_schedule("tandem/obstacle_tracks").rate_hz;
  for (const auto& src : scripted) source_rates_.emplace_back(src.source_id, src.rate_hz);
  for (const auto& src : external)
    for (const auto& m : roster)
      if (m.kind == "track_player" && m.name == "tracks-" + std::to_string(src.source_id))
        source_rates_.emplace_back(src.source_id, played_rate_hz);
  std::sort(source_rates_.begin(), source_rates_.end());
}

void TrackInputs::declare(runtime::PortSet& ports, runtime::Schedule needed_at) {
  if (ports.mode() == runtime::RunMode::Async) {
    all_sets_ = ports.input<msg::ObstacleTrackSet>("tandem/obstacle_tracks", {.external = true, .every_sample = true});
    all_singles_ = ports.input<msg::ObstacleTrack>("tandem/obstacle_track", {.external = true, .every_sample = true});
    return;
  }
  for (const auto& [id, rate] : source_rates_) {
    sources_.push_back(ports.input<msg::ObstacleTrackSet>(
        "tandem/obstacle_tracks", {.key = id, .frames = runtime::Schedule::at_rate(rate), .needed_at = needed_at}));
  }
}

void TrackInputs::take_arrivals(const runtime::StepIO& io) {
  if (io.mode() != runtime::RunMode::Async) return;
  accept_sets(io.get_all(all_sets_), io.t_ns(), io.stamp_now_ns());
  for (const auto* t : io.get_all(all_singles_)) fusion_.accept_single(observation(*t), io.t_ns(), io.stamp_now_ns());
}

void TrackInputs::take_frames(const runtime::StepIO& io) {
  if (io.mode() != runtime::RunMode::Lockstep) return;
  std::vector<const msg::ObstacleTrackSet*> sets;  // sources in ascending source_id
  for (const auto& h : sources_)
    if (const auto* set = io.get(h)) sets.push_back(set);
  accept_sets(sets, io.t_ns(), io.t_ns());
}

void TrackInputs::accept_sets(const std::vector<const msg::ObstacleTrackSet*>& sets, int64_t run_now_ns,
                              int64_t wall_now_ns) {
  for (const auto* set : sets) {
    scratch_.clear();
    for (const auto& t : set->tracks) scratch_.push_back(observation(t));
    fusion_.accept_set(set->source_id, scratch_, run_now_ns, wall_now_ns);
  }
}

}  // namespace tandem::shells
