# Obstacle track files (CSV and JSON lines) for `tandem inject` and the track player.
# Middleware-free: Eigen, nlohmann-json and the shared strict JSON reader.
tandem_add_core(tandem_obstacles_core src/track_file.cpp)
target_link_libraries(tandem_obstacles_core PUBLIC tandem_common)
