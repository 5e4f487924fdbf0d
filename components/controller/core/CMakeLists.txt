# Formation controller core: NSB tasks, Jacobians, combination, and the figure-eight reference.
# Middleware-free: Eigen, nlohmann-json and the shared strict JSON reader (tandem_common).
tandem_add_core(tandem_controller_core
  src/controller_params.cpp
  src/task_geometry.cpp
  src/reference_trajectory.cpp
  src/formation_controller.cpp
  src/track_fusion.cpp
)
target_link_libraries(tandem_controller_core PUBLIC tandem_common)
