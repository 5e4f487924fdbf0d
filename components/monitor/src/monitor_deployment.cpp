// The monitor's summary block on real deployments (issue 11): how the obstacle tracks of every
// declared source were validated (counted by cause, from the controller's telemetry), how an
// asynchronous run started and which members were lost and rejoined. (The inputs that went stale
// or missed their deadline, of every process, are merged in by the run host: async_counts.hpp.)
// Kept apart from monitor.cpp, whose figures describe the flight.
#include "monitor.hpp"

namespace tandem::shells {

void Monitor::add_deployment_summary(nlohmann::json& s, const runtime::RunResult& result) const {
  nlohmann::json tracks = {{"used_at_last_tick", last_tracks_used_}};
  nlohmann::json by_cause = nlohmann::json::object();
  for (std::size_t c = 0; c < kTrackRejectCauses.size(); ++c) by_cause[kTrackRejectCauses[c]] = tracks_rejected_[c];
  tracks["rejected_by_cause"] = by_cause;
  tracks["controller_ticks_without_fresh_inputs"] = inputs_missing_.total();
  tracks["controller_inputs_missing_episodes"] = inputs_missing_.to_json();
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& src : scenario_.obstacles)
    sources.push_back({{"source_id", src.source_id}, {"name", src.name}, {"kind", "scripted"}});
  for (const auto& src : scenario_.external_sources)
    sources.push_back({{"source_id", src.source_id}, {"name", src.name}, {"kind", "external"}, {"rate_hz", src.rate_hz}});
  tracks["sources"] = sources;
  s["obstacle_tracks"] = tracks;

  if (async_run_) {
    nlohmann::json st;
    st["all_inputs_after_s"] = result.startup.all_running_after_s ? nlohmann::json(*result.startup.all_running_after_s)
                                                                   : nlohmann::json(nullptr);
    nlohmann::json held = nlohmann::json::object();
    for (const auto& [id, h] : result.startup.held_s) held[std::to_string(id)] = h;
    st["held_initial_state_s_by_local_member_id"] = held;
    s["async_startup"] = st;
    // The async input counts (stale, deadline misses, rejected) of every process are merged
    // into "async_inputs" by whoever writes the final summary (components/app/src/async_counts.hpp).
    s["async_events"] = result.events;
  }
}

void InputsMissingLog::observe(double t_s, bool inputs_missing, uint64_t ticks_inputs_missing) {
  // A count below the last one comes from a restarted controller, which counts from 0.
  const uint64_t added = ticks_inputs_missing >= last_count_ ? ticks_inputs_missing - last_count_ : ticks_inputs_missing;
  last_count_ = ticks_inputs_missing;
  total_ += added;
  if (!inputs_missing) {
    open_ = false;
    return;
  }
  if (!open_) episodes_.push_back({.t_s = t_s});
  open_ = true;
  episodes_.back().t_last_s = t_s;
  episodes_.back().ticks += added;
}

nlohmann::json InputsMissingLog::to_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : episodes_) out.push_back({{"t_s", e.t_s}, {"t_last_s", e.t_last_s}, {"ticks", e.ticks}});
  return out;
}

}  // namespace tandem::shells
