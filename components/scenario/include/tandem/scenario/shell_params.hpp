// The parameters of each component shell, read from the effective scenario
// (runtime::ComponentContext::scenario) as a Drake system takes its parameters at construction.
//
// The host validated the whole scenario once (parse_scenario); each reader here reads only the
// blocks its shell needs, with the same block readers, so a block has one format. They still fail
// clearly (file "effective configuration" and the JSON path) on a missing or malformed key, e.g.
// when a component is handed a configuration of another version.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tandem/cable/cable_params.hpp"
#include "tandem/common/wind_field.hpp"
#include "tandem/controller/controller_params.hpp"
#include "tandem/helicopter/adaptation.hpp"
#include "tandem/helicopter/params.hpp"
#include "tandem/scenario/scenario.hpp"

namespace tandem::scenario {

/// The vehicle geometry other components attach to or check against, derived once from
/// $.helicopter.params. Kinematic vehicles stand for the same helicopters, so they use it too.
struct VehicleGeometry {
  double l_joint_m = 0.0;  // [m] CG to the cable joint, straight below a level vehicle
  double R_mr_m = 0.0;     // [m] main-rotor radius
};
VehicleGeometry vehicle_geometry(const nlohmann::json& effective);

struct HelicopterShellParams {
  helicopter::Params vehicle;                  // $.helicopter.params
  helicopter::AdaptationGains adaptation_gains;  // $.helicopter.adaptation_gains
  double gravity_m_s2 = 0.0, air_density_kg_m3 = 0.0;
  physics::SpringDamperParams cable_spring;    // the hook's spring, from $.cable
  std::vector<VehicleInit> vehicles;           // vehicle_id 1 then 2
  uint32_t command_latency_steps = 0;
};
HelicopterShellParams helicopter_shell_params(const nlohmann::json& effective);

struct KinematicVehicleShellParams {
  std::vector<VehicleInit> vehicles;  // vehicle_id 1 then 2
  double l_joint_m = 0.0;             // the helicopter's, so the cable attaches identically
  uint32_t command_latency_steps = 0;
};
KinematicVehicleShellParams kinematic_vehicle_shell_params(const nlohmann::json& effective);

struct CableShellParams {
  cable::CableParams cable;  // gravity and air density from $.environment, payload mass from $.payload
  std::vector<VehicleInit> vehicles;
  Eigen::Vector3d payload_initial_world_m = Eigen::Vector3d::Zero();
  std::string cable_initial = "ground";  // "ground" | "hanging"
  std::string coupling = "jacobi";       // "jacobi" | "gauss_seidel"
  double l_joint_m = 0.0;
};
CableShellParams cable_shell_params(const nlohmann::json& effective);

struct ControllerShellParams {
  controller::ControllerParams controller;
  std::vector<ObstacleSource> obstacles;         // scripted sources
  std::vector<ExternalSource> external_sources;  // sources outside tandem
  uint32_t command_latency_steps = 0;
};
ControllerShellParams controller_shell_params(const nlohmann::json& effective);

struct MissionShellParams {
  ReferenceSpec reference;
  std::vector<RhoStep> rho_schedule;
};
MissionShellParams mission_shell_params(const nlohmann::json& effective);

struct ObstacleSourcesParams {
  std::string scenario_name;  // for the error naming a source the scenario lacks
  std::vector<ObstacleSource> obstacles;
  std::vector<ExternalSource> external_sources;
};
/// For the obstacles shell (scripted sources) and the track player (external sources).
ObstacleSourcesParams obstacle_sources_params(const nlohmann::json& effective);

struct WindShellParams {
  physics::WindField field;  // the windows, then the constant wind as one more window
};
WindShellParams wind_shell_params(const nlohmann::json& effective);

struct MonitorShellParams {
  std::string name;  // the scenario's
  double duration_s = 0.0;
  uint32_t csv_rate_hz = 60;
  std::vector<RhoStep> rho_schedule;
  physics::WindField wind;
  std::vector<ObstacleSource> obstacles;
  std::vector<ExternalSource> external_sources;
  controller::ControllerParams controller;  // the distance band and gains the figures judge against
  VehicleGeometry geometry;
};
MonitorShellParams monitor_shell_params(const nlohmann::json& effective);

}  // namespace tandem::scenario
