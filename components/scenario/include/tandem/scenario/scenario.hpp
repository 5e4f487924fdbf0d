// Scenarios (scenarios/*.json): everything a run needs besides placement. Loading is strict:
// an unknown key, a missing key, a wrong type or a bad value is an error naming the file and
// the JSON path. The effective configuration (every default written out, overrides applied)
// is what components read (shell_params.hpp) and what the run saves; its hash identifies the
// run's inputs.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tandem/common/wind_field.hpp"

namespace tandem::scenario {

struct VehicleInit {
  uint32_t vehicle_id = 0;
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  // CG at t = 0
  double psi_rad = 0.0;
  std::string start = "ground";  // "ground": resting on the skids, rotor idling; "hover": in hover trim
};

struct StaticObstacle {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent_m = Eigen::Vector3d::Zero();
  double varsigma = 0.0;  // 0 = the controller's default
};

/// p(t) = center + radius [cos(w t + phase), sin(w t + phase), 0], w = 2 pi / period.
struct CircleObstacle {
  Eigen::Vector3d center_world_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double period_s = 0.0;
  double phase_rad = 0.0;
  double varsigma = 0.0;
};

/// A building: an axis-aligned box whose vertical walls are sub-sampled into fixed obstacle
/// points every `spacing_m` (horizontally and vertically), as the paper's city run does.
struct Building {
  Eigen::Vector3d min_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_world_m = Eigen::Vector3d::Zero();
  double spacing_m = 2.0;
};

struct ObstacleSource {
  uint32_t source_id = 0;
  std::string name;
  uint32_t rate_hz = 60;
  std::vector<StaticObstacle> static_points;
  std::vector<CircleObstacle> circles;
  std::vector<Building> buildings;
};

/// A source of obstacle tracks outside the scenario's scripts: a tracker, a script, another
/// team's DDS application (`tandem inject`, the external client of the tests). It publishes
/// on tandem/obstacle_tracks (sets, keyed by source_id) or tandem/obstacle_track (single
/// updates). The controller fuses its tracks after validation: finite fields, inside `bounds`
/// (when given), stamp not in the future, not stale (past valid_until_ns or older than
/// max_age_ns). In lock-step runs it is read only when a roster member plays it (a
/// track_player named "tracks-<source_id>"); live sources are for async runs.
struct ExternalSource {
  uint32_t source_id = 0;
  std::string name;
  double rate_hz = 10.0;            // expected rate; the default max age is three periods
  int64_t max_age_ns = 0;           // [ns] a track older than this is stale
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bounds;  // (min, max) [m], W
};

/// Reference of the payload: the paper's figure-eight, or rest-to-rest quintic segments
/// through timed waypoints (position, velocity, acceleration and jerk all analytic).
struct ReferenceSpec {
  std::string kind = "figure_eight";  // "figure_eight" | "waypoints"
  double radius_m = 6.0, period_s = 240.0, z0_m = 2.0, climb_m = 10.0;  // figure_eight
  std::vector<std::pair<double, Eigen::Vector3d>> waypoints;            // (t_s, p_m), t strictly increasing
};

struct RhoStep {
  double t_s = 0.0;
  double rho = 0.5;
};

/// The load share rho of a schedule at t: the last entry at or before t (the first at t = 0).
double rho_at(const std::vector<RhoStep>& schedule, double t_s);

struct Scenario {
  std::string file;
  std::string name;
  double duration_s = 0;
  uint64_t steps = 0;
  uint64_t seed = 0;
  double gravity_m_s2 = 9.7917;
  double air_density_kg_m3 = 1.151;
  std::vector<VehicleInit> vehicles;          // vehicle_id 1 then 2
  Eigen::Vector3d payload_initial_world_m = Eigen::Vector3d::Zero();
  std::string cable_initial = "ground";       // "ground" (slack, resting) | "hanging" (static equilibrium)
  /// [kg] $.payload.mass_kg when given (it replaces the cable block's payload_mass_kg); after
  /// loading, always the mass the cable model uses.
  std::optional<double> payload_mass_kg;
  ReferenceSpec reference;
  std::vector<RhoStep> rho_schedule;          // t strictly increasing, first at t = 0
  physics::WindField wind;                    // windows, then the constant wind as one more window
  Eigen::Vector3d wind_constant_world_m_s = Eigen::Vector3d::Zero();  // [m/s] $.wind.constant_v_world_m_s
  std::vector<ObstacleSource> obstacles;
  std::vector<ExternalSource> external_sources;  // optional key "external_sources"
  uint32_t window_steps = 32;                 // lock-step flow-control window W
  uint32_t progress_every_steps = 24;         // lock-step Progress batching P (RunOptions)
  uint32_t command_latency_steps = 0;         // extra latency of the velocity commands (0 = next step)
  /// Vehicle-cable coupling in lock-step: "jacobi" (both step from the states exchanged at t_k,
  /// in parallel) or "gauss_seidel" (the vehicles step first; the cable takes their states at
  /// t_k and t_{k+1}, so the two run one after the other).
  std::string coupling = "jacobi";
  uint32_t csv_rate_hz = 60;

  nlohmann::json effective;                   // what components read
  uint64_t config_hash = 0;                   // common::text_hash64 of effective.dump()

  double rho_at(double t_s) const;
};

/// Loads a scenario file, applies `--set path=value` overrides (path in dotted form, e.g.
/// "lockstep.window_steps=32"; the value is JSON, or a bare string) and an optional duration.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                       std::optional<double> duration_s = std::nullopt);
/// Sets the value at a dotted path ("a.b.0.c": keys and array indices) of a configuration; the
/// path must exist there (ConfigError "--set PATH: FILE has no key ..." otherwise).
void set_path(nlohmann::json& root, const std::string& dotted, const nlohmann::json& value, const std::string& file);
/// Parses and validates a whole configuration, e.g. an effective one written by a run (as the
/// host hands it to components in ComponentContext::scenario). Each component shell reads only
/// its own blocks of it (shell_params.hpp).
Scenario parse_scenario(const nlohmann::json& j, const std::string& source);

/// Wall sample points of a building (deterministic order: walls y-, x+, y+, x-; bottom to top).
std::vector<Eigen::Vector3d> building_wall_points(const Building& b);

}  // namespace tandem::scenario
