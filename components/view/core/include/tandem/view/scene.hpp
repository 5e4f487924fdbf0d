// The 3D scene of a run as foxglove.SceneUpdate messages (JSON encoding, with their JSON Schema),
// built from the run's own topics: the helicopters (a box per vehicle, with its attitude), each
// cable as a line strip of its nodes, the payload, the reference path and the current reference
// point, the obstacle tracks with their activation regions, the scenario's buildings and the
// wind as an arrow.
//
// Frame: `world`, ENU (x east, y north, z up), the convention of Foxglove's and ROS's world
// frames. tandem's world frame W is NWU (x north, y west, z up; idl/tandem_msgs.idl), so every
// position is converted as p_enu = (-p_w.y, p_w.x, p_w.z) and every attitude as
// q_enu_body = q_z(+90 deg) * q_w_body. The body frame stays FLU (x forward, y left, z up).
//
// Activation region of an obstacle (task 1, eq. 6): the obstacle counts when
// V = exp(-sum_k (xi_c,k - xi_o,k)^n / a_k) >= varsigma, i.e. the formation centre lies inside the
// ellipsoid-like surface with semi-axes r_k = (a_k * -ln(varsigma))^(1/n) (exact for n = 2,
// drawn as an ellipsoid for every n). a_k, n and varsigma come from the run's effective
// configuration (controller.task1_obstacles); a track's own varsigma > 0 overrides it.
//
// Middleware-free: plain message structs in, a JSON text out; the caller says when (log time).
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/msg/messages.hpp"

namespace tandem::view {

struct Box {
  std::array<double, 3> min_w_m, max_w_m;  // [m] W (NWU)
};

class SceneBuilder {
 public:
  /// Buildings and the activation shape from the run's effective configuration (RunConfig
  /// config_json); a configuration without them keeps the defaults (a = 2 m^2, n = 2, varsigma 1e-3).
  void set_config(const nlohmann::json& effective_config);
  void on_vehicle(const msg::VehicleState& m) { vehicles_[m.vehicle_id] = m; }
  void on_payload(const msg::PayloadState& m) { payload_ = m; }
  void on_cable(const msg::CableShape& m) { cable_ = m; }
  void on_reference(const msg::Reference& m);
  void on_tracks(const msg::ObstacleTrackSet& m) { tracks_[m.source_id] = m; }
  void on_wind(const msg::WindField& m) { wind_ = m; }
  /// Forgets the reference path (a new run, or a recording played again).
  void clear_path() { path_w_m_.clear(); }

  /// One foxglove.SceneUpdate (JSON text) at log time t_ns. The moving entities (vehicles,
  /// cables, payload, reference, wind) always; the many and mostly still ones (obstacles with
  /// their activation regions, buildings) only `with_static` (entities stay until replaced, so
  /// the caller sends them now and then for clients that joined late).
  std::string update_json(uint64_t t_ns, bool with_static) const;
  /// The JSON Schema of what update_json writes (foxglove.SceneUpdate's fields used here).
  static const std::string& json_schema();

  /// [m] semi-axes of the activation region of an obstacle with threshold `varsigma` (0 = the run's).
  std::array<double, 3> activation_semi_axes_m(double varsigma) const;
  const std::vector<Box>& buildings() const { return buildings_; }

 private:
  std::map<uint32_t, msg::VehicleState> vehicles_;
  std::optional<msg::PayloadState> payload_;
  std::optional<msg::CableShape> cable_;
  std::optional<msg::Reference> reference_;
  std::deque<std::array<double, 3>> path_w_m_;  // reference positions, oldest first
  std::map<uint32_t, msg::ObstacleTrackSet> tracks_;
  std::optional<msg::WindField> wind_;
  std::vector<Box> buildings_;
  double a_m_[3] = {2.0, 2.0, 2.0};
  int n_ = 2;
  double varsigma_ = 0.001;
};

/// The live page's status channel (tandem/live, JSON): the figures the page plots and its status
/// line, from the controller's telemetry, the reference, Progress and the RunConfig roster.
///   {"t_s", "e_xy_m" (|task-3 x-y error|), "e_altitude_m", "d_m", "load_share" (|F_1| / (|F_1| + |F_2|),
///    filtered), "rho", "potential_V", "active_obstacles", "inputs_missing" (async: telemetry flag bit 31),
///    "members": [{"name", "step"}]}
class LiveStatus {
 public:
  void on_telemetry(const msg::FormationTelemetry& m) { telemetry_ = m; }
  void on_reference(const msg::Reference& m) { rho_ = m.rho; }
  void on_progress(const msg::Progress& m) { steps_[m.component_id] = m.last_completed_step; }
  void on_run_config(const msg::RunConfig& m);
  std::string json_text(uint64_t t_ns) const;
  static const std::string& json_schema();

 private:
  std::optional<msg::FormationTelemetry> telemetry_;
  double rho_ = 0;
  std::map<uint32_t, int64_t> steps_;
  std::map<uint32_t, std::string> names_;
};

/// W (NWU) to ENU.
std::array<double, 3> enu_from_nwu(const std::array<double, 3>& p_w);
/// q_enu_body = q_z(+90 deg) * q_w_body, both [w, x, y, z].
std::array<double, 4> enu_quat_from_nwu(const std::array<double, 4>& q_w_body);

}  // namespace tandem::view
