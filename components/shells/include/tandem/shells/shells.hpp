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

/// The wind field a tandem/wind_field frame describes.
physics::WindField wind_from_msg(const msg::WindField& m);

}  // namespace tandem::shells
