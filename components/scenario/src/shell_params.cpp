#include "tandem/scenario/shell_params.hpp"

#include "blocks.hpp"

namespace tandem::scenario {

using config::JsonReader;
using namespace detail;

namespace {

/// The effective scenario's source name in every error of these readers.
const std::string kSource = "effective configuration";

/// The blocks a reader reads, into one Scenario (their effective forms are dropped: the input is
/// already effective).
struct Blocks {
  explicit Blocks(const nlohmann::json& effective) : root(effective, kSource) {}
  JsonReader root;
  Scenario s;
  nlohmann::json eff;
};

}  // namespace

VehicleGeometry vehicle_geometry(const nlohmann::json& effective) {
  Blocks b(effective);
  const helicopter::Params p = read_helicopter(b.root.child("helicopter"), kSource, b.eff).params;
  return {.l_joint_m = p.l_joint_m, .R_mr_m = p.R_mr_m};
}

HelicopterShellParams helicopter_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_environment(b.root.child("environment"), b.s, b.eff);
  read_vehicles(b.root.child("vehicles"), b.s, b.eff);
  read_payload(b.root.child("payload"), b.s, b.eff);
  HelicopterBlock h = read_helicopter(b.root.child("helicopter"), kSource, b.eff);
  const cable::CableParams cable = read_cable(b.root.child("cable"), kSource, b.s, b.eff);
  read_lockstep(b.root.child("lockstep"), b.s, b.eff);
  return {.vehicle = std::move(h.params),
          .adaptation_gains = std::move(h.adaptation_gains),
          .gravity_m_s2 = b.s.gravity_m_s2,
          .air_density_kg_m3 = b.s.air_density_kg_m3,
          .cable_spring = cable::spring_params(cable),
          .vehicles = std::move(b.s.vehicles),
          .command_latency_steps = b.s.command_latency_steps};
}

KinematicVehicleShellParams kinematic_vehicle_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_vehicles(b.root.child("vehicles"), b.s, b.eff);
  read_lockstep(b.root.child("lockstep"), b.s, b.eff);
  return {.vehicles = std::move(b.s.vehicles),
          .l_joint_m = vehicle_geometry(effective).l_joint_m,
          .command_latency_steps = b.s.command_latency_steps};
}

CableShellParams cable_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_environment(b.root.child("environment"), b.s, b.eff);
  read_vehicles(b.root.child("vehicles"), b.s, b.eff);
  read_payload(b.root.child("payload"), b.s, b.eff);
  CableShellParams p;
  p.cable = read_cable(b.root.child("cable"), kSource, b.s, b.eff);
  read_lockstep(b.root.child("lockstep"), b.s, b.eff);
  p.vehicles = std::move(b.s.vehicles);
  p.payload_initial_world_m = b.s.payload_initial_world_m;
  p.cable_initial = b.s.cable_initial;
  p.coupling = b.s.coupling;
  p.l_joint_m = vehicle_geometry(effective).l_joint_m;
  return p;
}

namespace {

/// $.obstacles and the optional $.external_sources.
void read_track_sources(Blocks& b) {
  read_obstacles(b.root.child("obstacles"), b.s, b.eff);
  if (b.root.has("external_sources")) read_external_sources(b.root.child("external_sources"), b.s, b.eff);
}

}  // namespace

ControllerShellParams controller_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  ControllerShellParams p;
  p.controller = read_controller(b.root.child("controller"), kSource, b.eff);
  read_track_sources(b);
  read_lockstep(b.root.child("lockstep"), b.s, b.eff);
  p.obstacles = std::move(b.s.obstacles);
  p.external_sources = std::move(b.s.external_sources);
  p.command_latency_steps = b.s.command_latency_steps;
  return p;
}

MissionShellParams mission_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_reference(b.root.child("reference"), b.s, b.eff);
  read_rho_schedule(b.root.child("rho_schedule"), b.s, b.eff);
  return {.reference = std::move(b.s.reference), .rho_schedule = std::move(b.s.rho_schedule)};
}

ObstacleSourcesParams obstacle_sources_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_header(b.root, b.s, b.eff);
  read_track_sources(b);
  return {.scenario_name = b.s.name,
          .obstacles = std::move(b.s.obstacles),
          .external_sources = std::move(b.s.external_sources)};
}

WindShellParams wind_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_header(b.root, b.s, b.eff);  // the constant wind lasts the run
  read_wind(b.root.child("wind"), b.s, b.eff);
  return {.field = std::move(b.s.wind)};
}

MonitorShellParams monitor_shell_params(const nlohmann::json& effective) {
  Blocks b(effective);
  read_header(b.root, b.s, b.eff);
  controller::ControllerParams controller = read_controller(b.root.child("controller"), kSource, b.eff);
  read_rho_schedule(b.root.child("rho_schedule"), b.s, b.eff);
  read_wind(b.root.child("wind"), b.s, b.eff);
  read_track_sources(b);
  read_monitor(b.root.child("monitor"), b.s, b.eff);
  return {.name = b.s.name,
          .duration_s = b.s.duration_s,
          .csv_rate_hz = b.s.csv_rate_hz,
          .rho_schedule = std::move(b.s.rho_schedule),
          .wind = std::move(b.s.wind),
          .obstacles = std::move(b.s.obstacles),
          .external_sources = std::move(b.s.external_sources),
          .controller = std::move(controller),
          .geometry = vehicle_geometry(effective)};
}

}  // namespace tandem::scenario
