# The transport API (headers only, no vendor code) that components, executors and backends use.
add_library(tandem_transport_api INTERFACE)
# Installed for outside applications (cmake/TandemExport.cmake): include/tandem/transport.
target_include_directories(tandem_transport_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:include>)
target_link_libraries(tandem_transport_api INTERFACE tandem_msgs)

# The DDS rules over QosProfile (qos_rules.hpp), on their own so that the backends that apply
# them (local) and the factory that links those backends each link them without a cycle.
add_library(tandem_transport_qos_rules STATIC src/qos_rules.cpp)
target_link_libraries(tandem_transport_qos_rules PUBLIC tandem_transport_api)

# tandem_transport: the factory, the QoS loader, the topic table and the bus self-check. It
# links the backends of components/runtime/transports/, each a static library with its own
# generated-code include directory, so the two generators' same-named headers never meet
# (dds-runtime.md A.3).
find_package(tinyxml2 REQUIRED CONFIG)  # Debian ships tinyxml2-config.cmake
find_package(Threads REQUIRED)
set(tandem_runtime_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(TANDEM_QOS_XML ${PROJECT_SOURCE_DIR}/qos/profiles.xml CACHE INTERNAL "")
set(TANDEM_RUNTIME_GENERATED_INCLUDE ${tandem_runtime_gen}/include CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${tandem_runtime_gen}/embedded_resources.cpp
         ${tandem_runtime_gen}/include/tandem/transport/generated/topics_json_types.hpp
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed_resources.py
          ${TANDEM_QOS_XML} ${TANDEM_TOPICS_JSON}
          ${tandem_runtime_gen}/embedded_resources.cpp
          ${tandem_runtime_gen}/include/tandem/transport/generated/topics_json_types.hpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed_resources.py ${TANDEM_QOS_XML} ${TANDEM_TOPICS_JSON}
  COMMENT "Embedding qos/profiles.xml and idl/topics.json into tandem_transport"
  VERBATIM)
add_custom_target(tandem_transport_embed DEPENDS ${tandem_runtime_gen}/embedded_resources.cpp)

add_library(tandem_transport STATIC
  src/transport.cpp
  src/qos_loader.cpp
  src/qos_xml.cpp
  src/topics.cpp
  src/selfcheck.cpp
  ${tandem_runtime_gen}/embedded_resources.cpp)
add_dependencies(tandem_transport tandem_transport_embed)
target_include_directories(tandem_transport
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${tandem_runtime_gen}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_transport
  PUBLIC tandem_transport_api tandem_transport_qos_rules
  PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> Threads::Threads)
target_link_libraries(tandem_transport PRIVATE tandem_transport_local)
if(TANDEM_WITH_FASTDDS)
  target_link_libraries(tandem_transport PRIVATE tandem_transport_fastdds)
  target_compile_definitions(tandem_transport PRIVATE TANDEM_HAVE_FASTDDS)
endif()
if(TANDEM_WITH_CYCLONEDDS)
  target_link_libraries(tandem_transport PRIVATE tandem_transport_cyclonedds)
  target_compile_definitions(tandem_transport PRIVATE TANDEM_HAVE_CYCLONEDDS)
endif()

# Tools: the cross-vendor wire probe (one side of a wire-matrix row per process) and the bus
# self-check.
find_package(CLI11 CONFIG REQUIRED)
add_executable(tandem_wire_probe tools/tandem_wire_probe.cpp)
target_include_directories(tandem_wire_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # sample_plan.hpp
target_link_libraries(tandem_wire_probe PRIVATE tandem_transport CLI11::CLI11)
add_executable(tandem_bus_check tools/tandem_bus_check.cpp)
target_link_libraries(tandem_bus_check PRIVATE tandem_transport CLI11::CLI11)
