# The component contract and the lock-step / asynchronous executors. Vendor-free: it talks to
# the transport API only.
add_library(tandem_executors STATIC src/executor.cpp src/lockstep_executor.cpp src/async_executor.cpp src/membership.cpp
  src/process_probe.cpp src/registry.cpp)
target_include_directories(tandem_executors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_executors PUBLIC tandem_transport_api tandem_common)
