#include "tandem/app/builtin_components.hpp"

#include "tandem/recorder/recorder_component.hpp"
#include "tandem/ros2_bridge/ros2_bridge_component.hpp"
#include "tandem/shells/shells.hpp"

namespace tandem::app {

void register_builtin_components() {
  auto& reg = runtime::ComponentRegistry::instance();
  if (reg.has("helicopter")) return;
  shells::register_helicopter_component(reg);
  shells::register_cable_component(reg);
  shells::register_controller_component(reg);
  shells::register_kinematic_vehicle_component(reg);
  shells::register_mission_component(reg);
  shells::register_obstacles_component(reg);
  shells::register_track_player_component(reg);
  shells::register_wind_component(reg);
  shells::register_monitor_component(reg);
  recorder::register_recorder_component(reg);
  ros2_bridge::register_ros2_bridge_component(reg);
}

}  // namespace tandem::app
