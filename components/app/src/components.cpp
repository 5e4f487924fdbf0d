#include "tandem/app/components.hpp"

namespace tandem::app {

void register_builtin_components() {
  auto& reg = runtime::ComponentRegistry::instance();
  if (reg.has("helicopter")) return;
  register_helicopter_component(reg);
  register_cable_component(reg);
  register_controller_component(reg);
  register_kinematic_vehicle_component(reg);
  register_mission_component(reg);
  register_obstacles_component(reg);
  register_wind_component(reg);
  register_monitor_component(reg);
}

}  // namespace tandem::app
