#include "monitor.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iomanip>

#include "tandem/shells/shells.hpp"
#include "tandem/common/digest.hpp"
#include "tandem/runtime/msg_eigen.hpp"

namespace tandem::shells {

namespace {

// One CSV field: doubles as "%.10g" (what the stream's setprecision(10) in the general format
// writes: std::to_chars with a precision is specified as that printf conversion, and skips the
// stream's locale machinery), integers in decimal.
void append_field(std::string& row, double v) {
  char buf[32];
  row.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10).ptr);
}
void append_field(std::string& row, uint32_t v) {
  char buf[16];
  row.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
template <class... Fields>
void append_fields(std::string& row, const Fields&... fields) {
  ((row += ',', append_field(row, fields)), ...);
}
using runtime::to_eigen;
/// Figures "after settling" leave out the take-off and the initial spreading of the formation.
constexpr double kSettleS = 20.0;
/// A re-activation of task 1 within this time of the last active sample continues the same
/// detection: the potential crosses zero repeatedly while the formation skims the boundary.
constexpr double kDetectionGapS = 1.0;

FidelitySettings fidelity_settings(const scenario::MonitorShellParams& sc) {
  const controller::ControllerParams& cp = sc.controller;
  FidelitySettings f;
  f.after_s = kSettleS;
  f.d_min_m = cp.d_min_m;
  f.d_max_m = cp.d_max_m;
  f.k_gamma1_1_rad_s = cp.k_gamma1_1;
  // Kinematic vehicles stand for the same helicopters, so they are checked with the same rotor
  // radius.
  f.vehicle_radius_m = sc.geometry.R_mr_m;
  f.duration_s = sc.duration_s;
  for (const auto& w : sc.wind.windows) {
    const double t0 = static_cast<double>(w.t_start_ns) * 1e-9, t1 = static_cast<double>(w.t_end_ns) * 1e-9;
    if (w.v_world_m_s.isZero()) continue;
    if (t0 > 0 && t0 < sc.duration_s) f.wind_change_times_s.push_back(t0);
    if (t1 > 0 && t1 < sc.duration_s) {
      f.wind_change_times_s.push_back(t1);
      f.wind_stop_times_s.push_back(t1);
    }
  }
  for (const auto& r : sc.rho_schedule) f.rho_phases.emplace_back(r.t_s, r.rho);
  for (const auto& src : sc.obstacles)
    for (const auto& b : src.buildings) f.buildings.push_back({b.min_world_m, b.max_world_m});
  return f;
}
}  // namespace

Monitor::Monitor(scenario::MonitorShellParams p, const runtime::ComponentContext& ctx)
    : scenario_(std::move(p)),
      run_dir_(ctx.host.run_dir.empty() ? std::string(".") : ctx.host.run_dir),
      host_(ctx.host),
      // One step after the controller's ticks (at the CSV rate), when its outputs of the tick exist.
      samples_(runtime::Schedule::at_rate(scenario_.csv_rate_hz, 1)),
      tracks_(scenario_.obstacles, scenario_.external_sources, ctx.mode, ctx.roster),
      async_run_(ctx.mode == runtime::RunMode::Async),
      detections_(kDetectionGapS, 1.0 / scenario_.csv_rate_hz),
      fidelity_(fidelity_settings(scenario_)) {
  scenario_buildings_empty_ = std::all_of(scenario_.obstacles.begin(), scenario_.obstacles.end(),
                                          [](const scenario::ObstacleSource& src) { return src.buildings.empty(); });
  for (std::size_t i = 0; i < scenario_.rho_schedule.size(); ++i) {
    Phase p;
    p.t_start_s = scenario_.rho_schedule[i].t_s;
    p.t_end_s = i + 1 < scenario_.rho_schedule.size() ? scenario_.rho_schedule[i + 1].t_s : scenario_.duration_s;
    p.rho = scenario_.rho_schedule[i].rho;
    phases_.push_back(p);
  }
}

void Monitor::declare_ports(runtime::PortSet& ports) {
  using runtime::table_schedule;
  // Every stream at its rate in the topic table; the controller's outputs (telemetry, commands)
  // carry the step after its tick.
  for (uint32_t id = 1; id <= 2; ++id) {
    vehicle_[id - 1] = ports.input<msg::VehicleState>(
        "tandem/vehicle_state", {.key = id, .frames = table_schedule("tandem/vehicle_state"), .needed_at = samples_});
    force_[id - 1] = ports.input<msg::LoadForce>(
        "tandem/load_force", {.key = id, .frames = table_schedule("tandem/load_force"), .needed_at = samples_});
  }
  payload_ = ports.input<msg::PayloadState>("tandem/payload_state",
                                            {.frames = table_schedule("tandem/payload_state"), .needed_at = samples_});
  telemetry_ = ports.input<msg::FormationTelemetry>(
      "tandem/formation_telemetry", {.frames = table_schedule("tandem/formation_telemetry", 1), .needed_at = samples_});
  reference_ = ports.input<msg::Reference>("tandem/reference", {.frames = table_schedule("tandem/reference"), .needed_at = samples_});
  for (uint32_t id = 1; id <= 2; ++id)
    command_[id - 1] = ports.input<msg::VelocityCommand>(
        "tandem/velocity_command", {.key = id, .frames = table_schedule("tandem/velocity_command", 1), .needed_at = samples_});
  cable_shape_ = ports.input<msg::CableShape>("tandem/cable_shape",
                                              {.frames = table_schedule("tandem/cable_shape"), .needed_at = samples_});
  tracks_.declare(ports, samples_);
}

void Monitor::initialize(runtime::StepIO&) {
  std::filesystem::create_directories(run_dir_);
  csv_.open(std::filesystem::path(run_dir_) / "timeseries.csv", std::ios::trunc);
  csv_ << "t_s,ref_x_m,ref_y_m,ref_z_m,payload_x_m,payload_y_m,payload_z_m,err_x_m,err_y_m,err_z_m,"
          "v1_x_m,v1_y_m,v1_z_m,v1_psi_rad,v1_vx_m_s,v1_vy_m_s,v1_vz_m_s,v2_x_m,v2_y_m,v2_z_m,v2_psi_rad,v2_vx_m_s,v2_vy_m_s,v2_vz_m_s,"
          "d_m,f1_n,f2_n,share1,rho,"
          "potential_V,active_obstacles,gamma1_rad,gamma2_rad,alpha_rad,e_gamma2_rad,ctrl_flags,payload_on_ground,"
          "v1_cmd_vx_m_s,v1_cmd_vy_m_s,v1_cmd_vz_m_s,v1_cmd_psi_dot_rad_s,v1_psi_dot_rad_s,"
          "v2_cmd_vx_m_s,v2_cmd_vy_m_s,v2_cmd_vz_m_s,v2_cmd_psi_dot_rad_s,v2_psi_dot_rad_s\n";
  csv_ << std::setprecision(10);
}

void Monitor::step(runtime::StepIO& io) {
  tracks_.take_arrivals(io);  // async: every sample since the last iteration, samples or not
  if (!samples_.contains(io.k())) return;
  const auto* v1 = io.get(vehicle_[0]);
  const auto* v2 = io.get(vehicle_[1]);
  const auto* pl = io.get(payload_);
  const auto* f1 = io.get(force_[0]);
  const auto* f2 = io.get(force_[1]);
  const auto* tm = io.get(telemetry_);
  const auto* ref = io.get(reference_);
  if (tm) {
    for (std::size_t c = 0; c < tracks_rejected_.size(); ++c) tracks_rejected_[c] = std::max(tracks_rejected_[c], tm->tracks_rejected[c]);
    last_tracks_used_ = tm->tracks_used;
    inputs_missing_.observe(static_cast<double>(io.k()) * 1e-3, (tm->flags & kTelemetryFlagInputsMissing) != 0,
                            tm->ticks_inputs_missing);
  }
  if (!(v1 && v2 && pl && f1 && f2 && ref)) return;  // async start-up, or before the first telemetry
  const double t = static_cast<double>(io.k()) * 1e-3;
  const Eigen::Vector3d p1 = to_eigen(v1->p_world_m), p2 = to_eigen(v2->p_world_m), pp = to_eigen(pl->p_world_m);
  // The reference frame is the one of the controller tick this sample follows.
  const Eigen::Vector3d err = pp - to_eigen(ref->p_m);
  const double d = (p1 - p2).norm();
  const double fsum = f1->norm_n + f2->norm_n;
  const double share = fsum > 0 ? f1->norm_n / fsum : 0.5;
  ++n_;
  for (int a = 0; a < 3; ++a) sq_err_[a] += err[a] * err[a];
  d_.add(d);
  if (t >= kSettleS) {
    ++n_settled_;
    for (int a = 0; a < 3; ++a) sq_err_settled_[a] += err[a] * err[a];
    d_settled_.add(d);
    if (tm && tm->active_obstacles == 0) d_settled_task1_inactive_.add(d);
  }
  for (auto& ph : phases_) {
    if (t < ph.t_start_s || t >= ph.t_end_s) continue;
    ph.share_sum += share;
    ++ph.n;
    if (t >= 0.5 * (ph.t_start_s + ph.t_end_s)) {
      ph.share_late_sum += share;
      ++ph.n_late;
    }
  }
  // Formation centre (xi_1 + xi_2 + xi_l) / 3, paper Section 3.3.
  const Eigen::Vector3d centre = (p1 + p2 + pp) / 3.0;
  // One pass over the tracks: per-track closest approach, and the track nearest now (to which
  // a detection at this instant is attributed).
  double nearest = 1e300;
  std::pair<uint32_t, uint32_t> nearest_track{0, 0};
  tracks_.take_frames(io);  // lock-step: each source's frame for this sample
  tracks_.fusion().obstacles_at(io.t_ns(), io.stamp_now_ns(), fused_, &fused_keys_);
  for (std::size_t i = 0; i < fused_.size(); ++i) {
    Track& rec = obstacle_distance_[fused_keys_[i]];
    const double dist = (centre - fused_[i].p_world_m).norm();
    if (dist < rec.min_distance_m) {
      rec.min_distance_m = dist;
      rec.t_min_s = t;
    }
    if (dist < nearest) {
      nearest = dist;
      nearest_track = fused_keys_[i];
    }
  }
  detections_.observe(t, tm && tm->active_obstacles > 0, nearest, nearest_track.first, nearest_track.second);
  observe_fidelity(io, t, d, share, err, ref->rho, tm && tm->active_obstacles > 0, *v1, *v2, pp, *ref);
  std::string& row = csv_row_;  // reused: no allocation per row
  row.clear();
  append_field(row, t);
  append_fields(row, ref->p_m[0], ref->p_m[1], ref->p_m[2], pp.x(), pp.y(), pp.z(), err.x(), err.y(), err.z(), p1.x(),
                p1.y(), p1.z(), v1->psi_rad, v1->v_world_m_s[0], v1->v_world_m_s[1], v1->v_world_m_s[2], p2.x(), p2.y(),
                p2.z(), v2->psi_rad, v2->v_world_m_s[0], v2->v_world_m_s[1], v2->v_world_m_s[2], d, f1->norm_n,
                f2->norm_n, share, ref->rho, tm ? tm->potential_V : 0.0, tm ? tm->active_obstacles : 0u,
                tm ? tm->gamma1_rad : 0.0, tm ? tm->gamma2_rad : 0.0, tm ? tm->alpha_rad : 0.0,
                tm ? tm->e_gamma2_rad : 0.0, tm ? tm->flags : 0u, pl->on_ground ? 1u : 0u);
  // Commanded (held over the last step, see observe_fidelity) and actual heading rate (Fig. 10).
  for (int i = 0; i < 2; ++i)
    append_fields(row, last_fidelity_.v_cmd[i][0], last_fidelity_.v_cmd[i][1], last_fidelity_.v_cmd[i][2],
                  last_fidelity_.v_cmd[i][3], last_fidelity_.v_actual[i][3]);
  row += '\n';
  csv_.write(row.data(), static_cast<std::streamsize>(row.size()));
  digest_ = common::Digest().u64(digest_).f64(err.x()).f64(err.y()).f64(err.z()).f64(d).f64(share).value();
}

void Monitor::observe_fidelity(runtime::StepIO& io, double t, double d, double share, const Eigen::Vector3d& err,
                               double rho, bool task1_active, const msg::VehicleState& v1, const msg::VehicleState& v2,
                               const Eigen::Vector3d& payload, const msg::Reference& ref) {
  FidelitySample f;
  f.t_s = t;
  f.d_m = d;
  f.task1_active = task1_active;
  f.payload_error_m = err;
  f.share_f1 = share;
  f.rho = rho;
  f.ref_v_m_s = to_eigen(ref.v_m_s);
  f.ref_a_m_s2 = to_eigen(ref.a_m_s2);
  // The command compared with a vehicle's velocity at t_k is the one it flew the step before
  // with: the newest frame valid at step k - 1. The frame published at this tick is valid only
  // from k (+ latency), so comparing it would charge the vehicles one controller period of lag.
  const msg::VehicleState* v[2] = {&v1, &v2};
  f.have_commands = true;
  for (int i = 0; i < 2; ++i) {
    if (const auto* c = io.get(command_[i]); c && (commands_[i].empty() || commands_[i].back().sample != c->sample)) {
      commands_[i].push_back(*c);
      if (commands_[i].size() > 4) commands_[i].erase(commands_[i].begin());
    }
    const msg::VelocityCommand* held = nullptr;
    for (const auto& c : commands_[i])
      if (c.valid_from_step + 1 <= io.k()) held = &c;
    f.have_commands = f.have_commands && held;
    const Eigen::Vector3d vw = to_eigen(v[i]->v_world_m_s);
    f.v_actual[i] << vw, heading_rate_world_rad_s(*v[i]);
    if (held) f.v_cmd[i] << to_eigen(held->v_world_m_s), held->psi_dot_rad_s;
  }
  const int64_t t_ns = io.t_ns();
  const Eigen::Vector3d p1 = to_eigen(v1.p_world_m), p2 = to_eigen(v2.p_world_m);
  f.gamma1_rad = d > 0 ? std::asin(std::clamp((p2.z() - p1.z()) / d, -1.0, 1.0)) : 0.0;  // paper eq. (1)
  f.wind_on_any_body = !scenario_.wind.at(p1, t_ns).isZero() || !scenario_.wind.at(p2, t_ns).isZero() ||
                       !scenario_.wind.at(payload, t_ns).isZero();
  if (!scenario_buildings_empty_) {
    f.bodies = {p1, p2, payload};
    if (const auto* shape = io.get(cable_shape_)) {
      f.nodes_per_cable = shape->nodes_per_cable;
      for (const auto& node : shape->p_world_m) f.bodies.push_back(to_eigen(node));
    }
  }
  fidelity_.observe(f);
  last_fidelity_ = std::move(f);
}

nlohmann::json Monitor::summary(const runtime::RunResult& result) const {
  nlohmann::json s;
  s["scenario"] = scenario_.name;
  s["deployment"] = host_.deployment;
  s["vendor_of_monitor_process"] = host_.vendor;
  s["simulated_s"] = scenario_.duration_s;
  s["samples"] = n_;
  auto rms = [](const double* sq, uint64_t n) {
    if (n == 0) return nlohmann::json(nullptr);  // no samples in the window: no figure, not 0
    return nlohmann::json{{"x", std::sqrt(sq[0] / n)}, {"y", std::sqrt(sq[1] / n)}, {"z", std::sqrt(sq[2] / n)}};
  };
  s["payload_tracking_rms_m"] = {{"whole_run", rms(sq_err_, n_)}, {"after_20_s", rms(sq_err_settled_, n_settled_)}};
  s["distance_d_m"] = {{"whole_run", d_.to_json()},
                       {"after_20_s", d_settled_.to_json()},
                       {"after_20_s_task1_inactive", d_settled_task1_inactive_.to_json()}};
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& ph : phases_) {
    phases.push_back({{"t_start_s", ph.t_start_s},
                      {"t_end_s", ph.t_end_s},
                      {"rho", ph.rho},
                      {"mean_share_f1", ph.n ? nlohmann::json(ph.share_sum / ph.n) : nlohmann::json(nullptr)},
                      {"mean_share_f1_second_half",
                       ph.n_late ? nlohmann::json(ph.share_late_sum / ph.n_late) : nlohmann::json(nullptr)}});
  }
  s["load_share_f1_over_f1_plus_f2"] = phases;
  // Per source: the closest approach of the formation centre to any of its tracks, and for
  // sources with few tracks, each track's.
  nlohmann::json obstacles = nlohmann::json::array();
  std::map<uint32_t, std::vector<std::pair<uint32_t, Track>>> by_source;
  for (const auto& [key, tr] : obstacle_distance_) by_source[key.first].emplace_back(key.second, tr);
  for (const auto& [src, list] : by_source) {
    nlohmann::json o = {{"source_id", src}, {"tracks", list.size()}};
    const auto best = std::min_element(list.begin(), list.end(),
                                       [](const auto& a, const auto& b) { return a.second.min_distance_m < b.second.min_distance_m; });
    o["min_distance_m"] = best->second.min_distance_m;
    o["closest_track_id"] = best->first;
    o["t_of_min_s"] = best->second.t_min_s;
    if (list.size() <= 16) {
      for (const auto& [id, tr] : list)
        o["per_track"].push_back({{"track_id", id}, {"min_distance_m", tr.min_distance_m}, {"t_of_min_s", tr.t_min_s}});
    }
    obstacles.push_back(o);
  }
  s["obstacle_min_distance_to_formation_centre"] = obstacles;
  s["obstacle_detections"] = detections_.to_json();
  s["fidelity"] = fidelity_.to_json();
  s["real_time_factor"] = result.realtime_factor;
  s["wall_s"] = result.wall_s;
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << result.final_digest;
  s["final_digest"] = hex.str();
  s["exit"] = result.status == runtime::RunStatus::Done ? "done" : "aborted: " + result.message;
  add_deployment_summary(s, result);  // external tracks, async start-up and failsafes
  return s;
}

void DetectionLog::observe(double t_s, bool active, double distance_m, uint32_t source_id, uint32_t track_id) {
  if (!active) return;
  if (detections_.empty() || t_s - detections_.back().t_last_active_s > gap_s_)
    detections_.push_back({.t_s = t_s, .distance_m = distance_m, .source_id = source_id, .track_id = track_id});
  detections_.back().t_last_active_s = t_s;
  detections_.back().active_s += period_s_;
}

nlohmann::json DetectionLog::to_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& d : detections_) {
    out.push_back(nlohmann::json{{"t_s", d.t_s},
                   {"t_last_active_s", d.t_last_active_s},
                   {"active_s", d.active_s},
                   {"source_id", d.source_id},
                   {"track_id", d.track_id},
                   {"distance_m", d.distance_m}});
  }
  return out;
}

void register_monitor_component(runtime::ComponentRegistry& reg) {
  reg.add("monitor", [](const runtime::ComponentContext& ctx) {
    return std::make_unique<Monitor>(scenario::monitor_shell_params(ctx.scenario), ctx);
  });
}

}  // namespace tandem::shells
