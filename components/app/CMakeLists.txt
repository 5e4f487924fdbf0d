# The composition root: the built-in component list, deployments, the run host and the tandem
# executable. Each CLI verb has its own file (src/verb_*.cpp), listed in main.cpp.
find_package(CLI11 REQUIRED)

add_library(tandem_app STATIC src/async_counts.cpp src/builtin_components.cpp src/child_process.cpp src/deployment.cpp
  src/launch_host.cpp src/run_host.cpp src/run_options.cpp src/run_plan.cpp src/security_plan.cpp)
target_include_directories(tandem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_app PUBLIC tandem_components tandem_recorder_component tandem_transport tandem_security
  CLI11::CLI11)

add_executable(tandem src/main.cpp src/verb_run.cpp src/verb_launch.cpp src/verb_inject.cpp src/verb_info_commands.cpp
  src/verb_security.cpp src/verb_record.cpp src/verb_info.cpp src/verb_replay.cpp src/verb_campaign.cpp src/verb_report.cpp)
target_link_libraries(tandem PRIVATE tandem_app CLI11::CLI11)
# The report program (Node, components/report) that `tandem report` runs from the source tree.
target_compile_definitions(tandem PRIVATE TANDEM_REPORT_DIR="${PROJECT_SOURCE_DIR}/components/report")
