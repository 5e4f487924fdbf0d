# Formation controller core: NSB tasks, Jacobians, combination, and the figure-eight reference.
# Middleware-free (Eigen and nlohmann-json only).
tandem_add_core(tandem_controller_core
  src/controller_params.cpp
  src/task_geometry.cpp
  src/reference_trajectory.cpp
  src/formation_controller.cpp
)
