# The composition root: the built-in component list, deployments, the run host and the tandem
# executable. Each CLI verb has its own file (src/verb_*.cpp), listed in main.cpp.
find_package(CLI11 REQUIRED)

add_library(tandem_app STATIC src/async_counts.cpp src/bounded_close.cpp src/builtin_components.cpp src/child_process.cpp src/data_dir.cpp
  src/deployment.cpp src/launch_host.cpp src/roudi.cpp src/run_host.cpp src/run_options.cpp src/run_plan.cpp src/security_plan.cpp
  src/campaign_dir.cpp src/campaign_slurm.cpp)
target_include_directories(tandem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_app PUBLIC tandem_components tandem_recorder_component tandem_transport tandem_security
  CLI11::CLI11)
target_link_libraries(tandem_app PUBLIC tandem_ros2_bridge)  # the ros2_bridge kind and verb

add_executable(tandem src/main.cpp src/verb_run.cpp src/verb_launch.cpp src/verb_inject.cpp src/verb_info_commands.cpp
  src/verb_security.cpp src/verb_record.cpp src/verb_info.cpp src/verb_replay.cpp src/verb_campaign.cpp src/verb_report.cpp
  src/verb_ros2_bridge.cpp src/verb_view.cpp)
target_link_libraries(tandem PRIVATE tandem_app tandem_view_server CLI11::CLI11)
# The data directory's fallback when the executable is not in an installed prefix (a build tree):
# the source tree (data_dir.hpp).
set_property(SOURCE src/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `tandem --version`: the project's version and the commit the build was configured from
# ("unknown" outside a git checkout; "-dirty" when the working tree had changes).
set(tandem_git_commit unknown)
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE tandem_git_describe OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE tandem_git_rc
                  ERROR_QUIET)
  if(tandem_git_rc EQUAL 0 AND tandem_git_describe)
    set(tandem_git_commit ${tandem_git_describe})
  endif()
endif()
set_property(SOURCE src/main.cpp APPEND PROPERTY COMPILE_DEFINITIONS TANDEM_VERSION="${PROJECT_VERSION}"
                                                                     TANDEM_GIT_COMMIT="${tandem_git_commit}")
