# The transport API (headers only, no vendor code) that components, executors and backends use.
add_library(tandem_transport_api INTERFACE)
target_include_directories(tandem_transport_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_transport_api INTERFACE tandem_msgs)

# Vendor backends: each a static library with its own generated-code include directory, so
# the two generators' same-named headers never meet (dds-runtime.md A.3).
if(TANDEM_WITH_FASTDDS)
  add_subdirectory(transports/fastdds)
endif()
if(TANDEM_WITH_CYCLONEDDS)
  add_subdirectory(transports/cyclonedds)
endif()

# The bus-core helper fills in the sources of tandem_transport (factory, local backend,
# QoS loader, topic table) below this line.
