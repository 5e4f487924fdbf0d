# `cmake --install BUILD --prefix PREFIX`: what a user runs, in the GNU layout.
#   bin/tandem
#   share/tandem/idl        the topic table and the IDL
#   share/tandem/qos        the QoS profiles and the vendor files
#   share/tandem/scenarios  the shipped scenarios
#   share/tandem/deploy     the shipped deployments
#   share/tandem/components/<area>/core/params  the parameter files the scenarios name
#   share/tandem/ros2/tandem_msgs  the ROS 2 interface package (generated; docs/ros2.md)
#   share/tandem/report     the report program with its npm packages (offline `tandem report`)
#   include/tandem, lib/libtandem_*.a, lib/cmake/tandem  find_package(tandem) for outside
#                           applications (cmake/TandemExport.cmake)
# The installed tandem finds share/tandem from its own path (components/app/src/data_dir.hpp).
# Tests, benchmarks and the libraries of tandem's own components are not installed.
include(GNUInstallDirs)
# Installing (and packaging: cpack runs the install) needs only what is installed, built first
# (deploy/package.sh builds the tandem target), not every test and benchmark of the tree.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(tandem_data_dest ${CMAKE_INSTALL_DATADIR}/tandem)

install(TARGETS tandem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(FILES ${PROJECT_SOURCE_DIR}/idl/topics.json DESTINATION ${tandem_data_dest}/idl)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION ${tandem_data_dest}/idl FILES_MATCHING PATTERN "*.idl"
        PATTERN codegen EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/qos/profiles.xml DESTINATION ${tandem_data_dest}/qos)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/qos/vendor DESTINATION ${tandem_data_dest}/qos)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${tandem_data_dest}/scenarios FILES_MATCHING PATTERN "*.json")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/ DESTINATION ${tandem_data_dest}/deploy FILES_MATCHING PATTERN "*.json")
# The scenarios name their parameter files relative to themselves
# ("../components/helicopter/core/params/xcell60.json"): installed at the same relative places,
# the installed scenarios are the shipped files byte for byte.
foreach(params_dir components/helicopter/core/params components/cable/core/params)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${params_dir}/ DESTINATION ${tandem_data_dest}/${params_dir}
          FILES_MATCHING PATTERN "*.json")
endforeach()

# The ROS 2 interface package, generated from the IDL at build time (idl/CMakeLists.txt): a ROS 2
# user builds it with colcon (docs/ros2.md).
install(DIRECTORY ${TANDEM_ROS2_PACKAGE_DIR} DESTINATION ${tandem_data_dest}/ros2)

# The report program: its sources, its lock file and the packages `npm ci` put in node_modules
# (deploy/build.sh runs it), so that the installed report needs no network.
set(tandem_report_src ${PROJECT_SOURCE_DIR}/components/report)
install(CODE "
  if(NOT IS_DIRECTORY \"${tandem_report_src}/node_modules\")
    message(FATAL_ERROR \"${tandem_report_src}/node_modules is missing: run 'npm ci' in ${tandem_report_src} (deploy/build.sh does) before installing\")
  endif()")
# The packages' own modes are kept, bar the executable bit some ship on WebAssembly modules
# (data that node loads; lintian: executable-not-elf-or-script); main.mjs is a node script.
install(DIRECTORY ${tandem_report_src}/src ${tandem_report_src}/node_modules DESTINATION ${tandem_data_dest}/report
        USE_SOURCE_PERMISSIONS PATTERN .npmignore EXCLUDE
        PATTERN "*.wasm" PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
        PATTERN "main.mjs" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES ${tandem_report_src}/package.json ${tandem_report_src}/package-lock.json
        DESTINATION ${tandem_data_dest}/report)

# The transport API and the vendor types for outside applications: find_package(tandem).
include(${CMAKE_CURRENT_LIST_DIR}/TandemExport.cmake)

# The Debian package of these rules (deploy/package.sh).
include(${CMAKE_CURRENT_LIST_DIR}/TandemPackage.cmake)
