# find_package(tandem CONFIG) for outside applications: the libraries, headers and CMake
# package files that `cmake --install` (and the Debian package) add to the GNU layout
# (included by cmake/TandemInstall.cmake):
#   include/tandem/msg/messages.hpp        the project's message structs (from the IDL)
#   include/tandem/transport/*.hpp         the neutral transport API
#   include/tandem/types/fastdds/          fastddsgen's classes of the IDL (tandem::types_fastdds)
#   include/tandem/types/cyclonedds/       idlc's C types of the IDL (tandem::types_cyclonedds)
#   lib/libtandem_*.a                      the transport, its backends and the vendor types
#   lib/cmake/tandem/                      tandemConfig.cmake, its version file, the targets
# Targets (namespace tandem::):
#   transport         make_participant, the topic table, the QoS profiles, every compiled-in
#                     backend (links the vendor libraries it needs; vendor headers stay inside)
#   msgs              the message structs only (header-only)
#   types_fastdds     fastddsgen's types, for a client on Fast DDS's own API
#   types_cyclonedds  idlc's types, for a client on Cyclone DDS's own C API
# An example: examples/obstacle_source (docs/outside-applications.md). The installed headers
# include only each other, the standard library and the vendors' headers; tests/install/
# find_package.sh compiles every one of them against the installed prefix alone.
include(CMakePackageConfigHelpers)

add_subdirectory(${PROJECT_SOURCE_DIR}/idl/vendor_types ${PROJECT_BINARY_DIR}/idl/vendor_types)

set(tandem_export_targets tandem_msgs tandem_transport_api tandem_transport_qos_rules tandem_transport_local
    tandem_transport)
set(tandem_export_vendors "")
if(TANDEM_WITH_FASTDDS)
  list(APPEND tandem_export_targets tandem_transport_fastdds tandem_types_fastdds)
  list(APPEND tandem_export_vendors fastdds)
endif()
if(TANDEM_WITH_CYCLONEDDS)
  list(APPEND tandem_export_targets tandem_transport_cyclonedds tandem_types_cyclonedds)
  list(APPEND tandem_export_vendors cyclonedds)
endif()
foreach(t IN LISTS tandem_export_targets)
  string(REGEX REPLACE "^tandem_" "" export_name ${t})
  get_target_property(have_name ${t} EXPORT_NAME)
  if(NOT have_name)
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${export_name})
  endif()
endforeach()
# The build builds them by default; deploy/package.sh builds this target with tandem.
add_custom_target(tandem_exported)
add_dependencies(tandem_exported ${tandem_export_targets})

set(tandem_cmake_dest ${CMAKE_INSTALL_LIBDIR}/cmake/tandem)
install(TARGETS ${tandem_export_targets} EXPORT tandemTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/components/runtime/transport/include/tandem/transport
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tandem FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/generated/msgs/tandem/msg/messages.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tandem/msg)
if(TANDEM_WITH_FASTDDS)
  install(FILES ${TANDEM_TYPES_FASTDDS_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tandem/types/fastdds)
endif()
if(TANDEM_WITH_CYCLONEDDS)
  install(FILES ${TANDEM_TYPES_CYCLONEDDS_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tandem/types/cyclonedds)
endif()
install(EXPORT tandemTargets NAMESPACE tandem:: DESTINATION ${tandem_cmake_dest})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/tandemConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tandemConfig.cmake INSTALL_DESTINATION ${tandem_cmake_dest})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tandemConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tandemConfig.cmake ${PROJECT_BINARY_DIR}/tandemConfigVersion.cmake
        DESTINATION ${tandem_cmake_dest})
