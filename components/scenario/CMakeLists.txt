# The scenario model (scenarios/*.json): what every shell and the app read. Middleware-free:
# plain structs and strict JSON reading; no runtime, shell or app code.
add_library(tandem_scenario STATIC src/scenario.cpp src/shell_params.cpp src/campaign.cpp src/campaign_expression.cpp
                                   src/campaign_report.cpp)
target_include_directories(tandem_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_scenario PUBLIC tandem_common tandem_helicopter_core tandem_cable_core
                                             tandem_controller_core)
