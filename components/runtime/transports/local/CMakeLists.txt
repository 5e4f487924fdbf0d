# The in-process backend: no network and no serialisation; the reference and the fast path.
add_library(tandem_transport_local STATIC src/local_backend.cpp)
target_include_directories(tandem_transport_local PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../transport/src)  # backends.hpp
target_link_libraries(tandem_transport_local PUBLIC tandem_transport_api PRIVATE tandem_transport_qos_rules)
