# Header-only physics laws shared by several cores (no DDS, no wall clock).
add_library(tandem_common INTERFACE)
target_include_directories(tandem_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_common INTERFACE Eigen3::Eigen)
