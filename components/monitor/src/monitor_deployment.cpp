// The monitor's end of run: summary.json's block on real deployments (how the obstacle tracks
// of every declared source were validated, counted by cause from the controller's telemetry;
// how an asynchronous run started; which members were lost and rejoined; the inputs that went
// stale or missed their deadline, of every process, are merged in by the run host:
// components/app/src/async_counts.hpp), and the human summary printed at the end of a run.
// Kept apart from monitor.cpp, whose figures describe the flight.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "monitor.hpp"

namespace tandem::shells {

namespace {

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// "x 0.031, y 0.027, z 0.004" of an {x, y, z} block; "none" for null.
std::string xyz(const nlohmann::json& v) {
  if (v.is_null()) return "none";
  return "x " + fixed(v.at("x"), 3) + ", y " + fixed(v.at("y"), 3) + ", z " + fixed(v.at("z"), 3);
}

/// "2.981 .. 3.072" of a {min, max} block; "none" for null.
std::string range(const nlohmann::json& v) {
  if (v.is_null()) return "none";
  return fixed(v.at("min"), 3) + " .. " + fixed(v.at("max"), 3);
}

/// The figures a user looks at first, from summary.json, and where the files are.
std::vector<std::string> human_summary(const nlohmann::json& s, const std::string& run_dir) {
  std::vector<std::string> out;
  out.push_back("summary: " + s.at("scenario").get<std::string>() + " on " + s.at("deployment").get<std::string>() +
                " (" + s.at("vendor_of_monitor_process").get<std::string>() + "), " +
                fixed(s.at("simulated_s"), 1) + " s simulated, real-time factor " + fixed(s.at("real_time_factor"), 2) +
                " (" + fixed(s.at("wall_s"), 1) + " s wall time in all)");
  const auto& rms = s.at("payload_tracking_rms_m");
  out.push_back("  payload tracking RMS [m]: after 20 s " + xyz(rms.at("after_20_s")) + "; whole run " +
                xyz(rms.at("whole_run")));
  const auto& d = s.at("distance_d_m");
  out.push_back("  distance d [m]: after 20 s " + range(d.at("after_20_s")) + "; whole run " + range(d.at("whole_run")));
  std::string share;
  for (const auto& ph : s.at("load_share_f1_over_f1_plus_f2")) {
    const auto& m = ph.at("mean_share_f1_second_half").is_null() ? ph.at("mean_share_f1") : ph.at("mean_share_f1_second_half");
    share += (share.empty() ? "" : ", ") + ("rho " + fixed(ph.at("rho"), 2) + ": " + (m.is_null() ? "none" : fixed(m, 3)));
  }
  out.push_back("  load share f1/(f1+f2) per rho phase: " + (share.empty() ? "no phases" : share));
  const nlohmann::json* closest = nullptr;
  for (const auto& o : s.at("obstacle_min_distance_to_formation_centre"))
    if (!closest || o.at("min_distance_m").get<double>() < closest->at("min_distance_m").get<double>()) closest = &o;
  out.push_back(closest ? "  closest obstacle approach: " + fixed(closest->at("min_distance_m"), 2) + " m (source " +
                              closest->at("source_id").dump() + ", track " + closest->at("closest_track_id").dump() +
                              ", t = " + fixed(closest->at("t_of_min_s"), 1) + " s)"
                        : std::string("  closest obstacle approach: no obstacle tracks"));
  std::string times;
  for (const auto& det : s.at("obstacle_detections")) times += (times.empty() ? "" : ", ") + fixed(det.at("t_s"), 1);
  out.push_back("  obstacle detections: " + std::to_string(s.at("obstacle_detections").size()) +
                (times.empty() ? "" : " (t = " + times + " s)"));
  out.push_back("  final digest " + s.at("final_digest").get<std::string>());
  const std::filesystem::path dir(run_dir);
  out.push_back("  run directory: " + dir.string());
  out.push_back("  every figure: " + (dir / "summary.json").string() + "; per sample: " + (dir / "timeseries.csv").string());
  return out;
}

}  // namespace

runtime::EndReport Monitor::end_run(const runtime::RunEnd& end) {
  csv_.flush();
  const nlohmann::json s = summary(end.result);
  const std::filesystem::path file = std::filesystem::path(run_dir_) / "summary.json";
  std::ofstream(file) << s.dump(2) << "\n";
  runtime::EndReport r;
  if (end.result.status == runtime::RunStatus::Done) r.log = human_summary(s, run_dir_);
  else r.log.push_back("summary of the aborted run: " + file.string());
  return r;
}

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
    s["async_events"] = result.membership_changes;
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
