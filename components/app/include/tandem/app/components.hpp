// The built-in component kinds. Each shell registers itself under its kind name; the tandem
// executable registers them all before it reads a deployment.
#pragma once
#include "tandem/common/wind_field.hpp"
#include "tandem/runtime/component.hpp"

namespace tandem::app {

void register_helicopter_component(runtime::ComponentRegistry& reg);
void register_cable_component(runtime::ComponentRegistry& reg);
void register_controller_component(runtime::ComponentRegistry& reg);
void register_kinematic_vehicle_component(runtime::ComponentRegistry& reg);
void register_mission_component(runtime::ComponentRegistry& reg);
void register_obstacles_component(runtime::ComponentRegistry& reg);
void register_wind_component(runtime::ComponentRegistry& reg);
void register_monitor_component(runtime::ComponentRegistry& reg);

/// The wind field a tandem/wind_field frame describes.
physics::WindField wind_from_msg(const msg::WindField& m);

/// All of the above, once (safe to call repeatedly).
void register_builtin_components();

}  // namespace tandem::app
