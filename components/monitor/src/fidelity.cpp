#include "fidelity.hpp"

#include <algorithm>

namespace tandem::shells {

double signed_distance_to_box(const Eigen::Vector3d& p, const Box& b) {
  const Eigen::Vector3d below = b.min_world_m - p, above = p - b.max_world_m;
  const Eigen::Vector3d outside = below.cwiseMax(above).cwiseMax(Eigen::Vector3d::Zero());
  if (outside.squaredNorm() > 0) return outside.norm();
  // Inside (or on the surface): minus the distance to the nearest face.
  return below.cwiseMax(above).maxCoeff();
}

FidelityMetrics::FidelityMetrics(FidelitySettings s) : k_(std::move(s)) {
  for (std::size_t i = 0; i < k_.rho_phases.size(); ++i) {
    SharePhase p;
    p.t_start_s = k_.rho_phases[i].first;
    p.rho = k_.rho_phases[i].second;
    p.t_end_s = i + 1 < k_.rho_phases.size() ? k_.rho_phases[i + 1].first : k_.duration_s;
    share_.push_back(p);
  }
  for (double t : k_.wind_stop_times_s) recovery_.push_back({.t_stop_s = t});
}

const char* FidelityMetrics::window_name(int w) {
  switch (w) {
    case kAfterSettling: return "after_settling";
    case kCalm: return "calm";
    case kWindSteps: return "wind_steps";
    case kTurns: return "turns";
    default: return "?";
  }
}

bool FidelityMetrics::in_window_after(const std::vector<double>& times, double t, double width) const {
  return std::any_of(times.begin(), times.end(), [&](double t0) { return t >= t0 && t < t0 + width; });
}

void FidelityMetrics::observe(const FidelitySample& s) {
  const double t = s.t_s;
  if (s.task1_active) last_task1_s_ = t;
  if (s.wind_on_any_body) last_wind_s_ = t;
  const bool settled = t >= k_.after_s;
  // A task-1 episode runs while task 1 is active and task1_settle_s after (strictly less).
  const bool task1_episode = s.task1_active || t - last_task1_s_ < k_.task1_settle_s;

  if (settled && !task1_episode) {
    ++band_n_;
    if (s.d_m >= k_.d_min_m - k_.d_tolerance_m && s.d_m <= k_.d_max_m + k_.d_tolerance_m) ++band_in_;
  }

  // Time since rho last changed (the first phase starts the run: no change to settle from).
  double rho_since_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < share_.size(); ++i)
    if (t >= share_[i].t_start_s) rho_since_s = t - share_[i].t_start_s;
  const bool calm_air = settled && !task1_episode && !s.wind_on_any_body && t - last_wind_s_ >= k_.calm_settle_s;
  const bool calm = calm_air && rho_since_s >= k_.rho_settle_s;

  if (s.have_commands && settled) {
    const double vh2 = s.ref_v_m_s.x() * s.ref_v_m_s.x() + s.ref_v_m_s.y() * s.ref_v_m_s.y();
    const double turn_rate =
        vh2 > 1e-12 ? (s.ref_v_m_s.x() * s.ref_a_m_s2.y() - s.ref_v_m_s.y() * s.ref_a_m_s2.x()) / vh2 : 0.0;
    const bool in_window[kWindowCount] = {true, calm, in_window_after(k_.wind_change_times_s, t, k_.wind_step_window_s),
                                          std::fabs(turn_rate) >= k_.turn_rate_threshold_rad_s};
    for (int v = 0; v < 2; ++v) {
      const Eigen::Vector4d e = s.v_cmd[v] - s.v_actual[v];
      for (int w = 0; w < kWindowCount; ++w)
        if (in_window[w]) vel_[v][w].add({e[0], e[1], e[2], e[3]});
    }
  }

  for (auto& p : share_) {
    if (t < p.t_start_s || t >= p.t_end_s) continue;
    if (!p.seen) {
      p.seen = true;
      p.gamma1_start_rad = s.gamma1_rad;
    }
    const double err = s.share_f1 - p.rho;
    if (calm_air && !p.settled && std::fabs(err) <= k_.share_tolerance) {
      p.settled = true;
      p.t_settled_s = t;
      p.gamma1_settled_rad = s.gamma1_rad;
    }
    if (calm_air && p.settled) {
      p.sum_share += s.share_f1;
      p.sum_err_sq += err * err;
      ++p.n;
      p.n_within += std::fabs(err) <= k_.share_tolerance;
    }
  }

  for (auto& r : recovery_) {
    if (t < r.t_stop_s || t >= r.t_stop_s + k_.recovery_window_s) continue;
    r.sum_sq_xy += s.payload_error_m.head<2>().squaredNorm();
    ++r.n;
  }

  if (!k_.buildings.empty()) {
    bool inside = false;
    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
      const std::size_t kind = i < 2 ? 0 : i == 2 ? 1 : 2;
      const double radius_m = kind == 0 ? k_.vehicle_radius_m : 0.0;
      for (const Box& b : k_.buildings) {
        const double c = signed_distance_to_box(s.bodies[i], b) - radius_m;
        inside = inside || c < 0;
        clearance_by_kind_m_[kind] = std::min(clearance_by_kind_m_[kind], c);
        if (c < clearance_m_) {
          clearance_m_ = c;
          clearance_t_s_ = t;
          clearance_body_ = body_name(i, s.nodes_per_cable);
        }
      }
    }
    bodies_inside_samples_ += inside;
  }
}

std::string FidelityMetrics::body_name(std::size_t i, uint32_t nodes_per_cable) {
  if (i == 0) return "vehicle_1";
  if (i == 1) return "vehicle_2";
  if (i == 2) return "payload";
  const std::size_t j = i - 3, n = nodes_per_cable ? nodes_per_cable : 1;
  return "cable_" + std::to_string(j / n + 1) + "_node_" + std::to_string(j % n + 1);
}

double FidelityMetrics::band_fraction() const {
  return band_n_ ? static_cast<double>(band_in_) / static_cast<double>(band_n_) : std::nan("");
}

nlohmann::json FidelityMetrics::to_json() const {
  using nlohmann::json;
  json out;
  out["definitions"] = {{"after_s", k_.after_s},
                        {"task1_settle_s", k_.task1_settle_s},
                        {"calm_settle_s", k_.calm_settle_s},
                        {"rho_settle_s", k_.rho_settle_s},
                        {"share_tolerance", k_.share_tolerance},
                        {"wind_step_window_s", k_.wind_step_window_s},
                        {"turn_rate_threshold_rad_s", k_.turn_rate_threshold_rad_s},
                        {"recovery_window_s", k_.recovery_window_s}};
  out["distance_band"] = {{"band_m", {k_.d_min_m, k_.d_max_m}},
                          {"tolerance_m", k_.d_tolerance_m},
                          {"samples", band_n_},
                          {"fraction_inside", band_n_ ? json(band_fraction()) : json(nullptr)}};
  json vel;
  for (int v = 0; v < 2; ++v) {
    json per;
    for (int w = 0; w < kWindowCount; ++w) {
      const auto& a = vel_[v][w];
      per[window_name(w)] = a.n ? json{{"x_m_s", a.rms(0)},
                                       {"y_m_s", a.rms(1)},
                                       {"z_m_s", a.rms(2)},
                                       {"psi_dot_rad_s", a.rms(3)},
                                       {"samples", a.n}}
                                : json(nullptr);
    }
    vel["vehicle_" + std::to_string(v + 1)] = per;
  }
  out["velocity_tracking_rms"] = vel;
  json share = json::array();
  for (const auto& p : share_) {
    const double n = static_cast<double>(p.n);
    const double dgamma1 = p.gamma1_settled_rad - p.gamma1_start_rad;
    share.push_back({{"t_start_s", p.t_start_s},
                     {"t_end_s", p.t_end_s},
                     {"rho", p.rho},
                     {"settle_s", p.settled ? json(p.t_settled_s - p.t_start_s) : json(nullptr)},
                     {"gamma1_change_to_settle_rad", p.settled ? json(dgamma1) : json(nullptr)},
                     {"law_min_settle_s", p.settled && k_.k_gamma1_1_rad_s > 0
                                              ? json(std::fabs(dgamma1) / k_.k_gamma1_1_rad_s)
                                              : json(nullptr)},
                     {"calm_samples", p.n},
                     {"fraction_within_tolerance", p.n ? json(static_cast<double>(p.n_within) / n) : json(nullptr)},
                     {"mean_share_f1", p.n ? json(p.sum_share / n) : json(nullptr)},
                     {"mean_error", p.n ? json(p.sum_share / n - p.rho) : json(nullptr)},
                     {"rms_error", p.n ? json(std::sqrt(p.sum_err_sq / n)) : json(nullptr)}});
  }
  out["load_share_calm"] = share;
  json rec = json::array();
  for (const auto& r : recovery_)
    rec.push_back({{"t_wind_stop_s", r.t_stop_s},
                   {"samples", r.n},
                   {"payload_xy_rms_m", r.n ? json(std::sqrt(r.sum_sq_xy / static_cast<double>(r.n))) : json(nullptr)}});
  out["wind_recovery"] = rec;
  if (k_.buildings.empty() || !std::isfinite(clearance_m_)) {
    out["buildings"] = nullptr;
  } else {
    out["buildings"] = {{"boxes", k_.buildings.size()},
                        {"min_clearance_m", clearance_m_},
                        {"t_of_min_s", clearance_t_s_},
                        {"body_of_min", clearance_body_},
                        {"samples_with_a_body_inside", bodies_inside_samples_},
                        {"vehicle_radius_m", k_.vehicle_radius_m}};
    const char* kinds[3] = {"vehicles_rotor_disc", "payload", "cable_nodes"};
    for (int i = 0; i < 3; ++i)
      out["buildings"]["min_clearance_by_body_m"][kinds[i]] =
          std::isfinite(clearance_by_kind_m_[i]) ? json(clearance_by_kind_m_[i]) : json(nullptr);
  }
  return out;
}

}  // namespace tandem::shells
