// The built-in component shells. Each shell registers itself under its kind name through one
// of these functions; the composition root (components/app) calls them before it reads a
// deployment. Shells depend on the runtime, the scenario model and their cores, never on the app.
#pragma once
#include "tandem/common/wind_field.hpp"
#include "tandem/runtime/component.hpp"

namespace tandem::shells {

void register_helicopter_component(runtime::ComponentRegistry& reg);
void register_cable_component(runtime::ComponentRegistry& reg);
void register_controller_component(runtime::ComponentRegistry& reg);
void register_kinematic_vehicle_component(runtime::ComponentRegistry& reg);
void register_mission_component(runtime::ComponentRegistry& reg);
void register_obstacles_component(runtime::ComponentRegistry& reg);
void register_track_player_component(runtime::ComponentRegistry& reg);
void register_wind_component(runtime::ComponentRegistry& reg);
void register_monitor_component(runtime::ComponentRegistry& reg);

/// tandem/formation_telemetry flags: set when a controller tick ran without a fresh vehicle,
/// payload, load force or reference sample (async only), so the controller commanded nothing.
constexpr uint32_t kTelemetryFlagInputsMissing = 1u << 31;

/// World heading rate of a vehicle from its body rates: psi_dot = (w_y sin(phi) + w_z cos(phi)) /
/// cos(theta) (3-2-1 Euler angles of q_world_body, body FLU).
double heading_rate_world_rad_s(const msg::VehicleState& v);

/// The wind field a tandem/wind_field frame describes.
physics::WindField wind_from_msg(const msg::WindField& m);

}  // namespace tandem::shells
