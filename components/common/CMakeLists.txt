# Header-only laws and utilities shared by several cores and shells (no DDS, no wall clock):
# the hook spring, the wind field, strict JSON reading.
add_library(tandem_common INTERFACE)
target_include_directories(tandem_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_common INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
