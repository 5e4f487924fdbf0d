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
  tracks["controller_ticks_without_fresh_inputs"] = ticks_inputs_missing_;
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

}  // namespace tandem::shells
