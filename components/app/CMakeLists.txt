# The scenario model shared by the shells, the shells' registry, the monitor, and the tandem
# executable (run / launch / components / topics / selfcheck).
find_package(CLI11 REQUIRED)

add_library(tandem_scenario STATIC src/scenario.cpp)
target_include_directories(tandem_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_scenario PUBLIC tandem_common tandem_runtime tandem_helicopter_core tandem_cable_core
                                             tandem_controller_core)

# The component shells (each in its own area directory) plus the monitor.
add_library(tandem_components STATIC
  src/components.cpp
  src/monitor.cpp
  ${PROJECT_SOURCE_DIR}/components/helicopter/component/src/helicopter_component.cpp
  ${PROJECT_SOURCE_DIR}/components/cable/component/src/cable_component.cpp
  ${PROJECT_SOURCE_DIR}/components/controller/component/src/controller_component.cpp
  ${PROJECT_SOURCE_DIR}/components/kinematic/component/src/kinematic_vehicle_component.cpp
  ${PROJECT_SOURCE_DIR}/components/mission/src/mission_component.cpp
  ${PROJECT_SOURCE_DIR}/components/obstacles/src/obstacles_component.cpp
  ${PROJECT_SOURCE_DIR}/components/wind/src/wind_component.cpp)
target_include_directories(tandem_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                    ${PROJECT_SOURCE_DIR}/components/mission/include)
target_link_libraries(tandem_components PUBLIC tandem_scenario tandem_runtime)

add_library(tandem_app STATIC src/deployment.cpp src/run_host.cpp)
target_include_directories(tandem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_app PUBLIC tandem_components tandem_transport)

add_executable(tandem src/main.cpp)
target_link_libraries(tandem PRIVATE tandem_app CLI11::CLI11)
