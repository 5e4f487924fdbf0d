# The component shells, each in its own area directory, plus the monitor: one library that the
# composition root (components/app) and the component tests link.
add_library(tandem_components STATIC
  ${PROJECT_SOURCE_DIR}/components/helicopter/component/src/helicopter_component.cpp
  ${PROJECT_SOURCE_DIR}/components/cable/component/src/cable_component.cpp
  ${PROJECT_SOURCE_DIR}/components/controller/component/src/controller_component.cpp
  ${PROJECT_SOURCE_DIR}/components/kinematic/component/src/kinematic_vehicle_component.cpp
  ${PROJECT_SOURCE_DIR}/components/mission/src/mission_component.cpp
  ${PROJECT_SOURCE_DIR}/components/obstacles/src/obstacles_component.cpp
  ${PROJECT_SOURCE_DIR}/components/obstacles/src/track_inputs.cpp
  ${PROJECT_SOURCE_DIR}/components/obstacles/src/track_player_component.cpp
  ${PROJECT_SOURCE_DIR}/components/wind/src/wind_component.cpp
  ${PROJECT_SOURCE_DIR}/components/monitor/src/monitor.cpp
  ${PROJECT_SOURCE_DIR}/components/monitor/src/monitor_deployment.cpp
  ${PROJECT_SOURCE_DIR}/components/monitor/src/fidelity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/heading_rate.cpp)
target_include_directories(tandem_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                    ${PROJECT_SOURCE_DIR}/components/monitor/src
                                                    ${PROJECT_SOURCE_DIR}/components/mission/include)
target_link_libraries(tandem_components PUBLIC tandem_scenario tandem_executors tandem_obstacles_core)
