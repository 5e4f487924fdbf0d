# Kinematic vehicles (q_dot = v_c) and quasi-static / given-swing payload models.
# Middleware-free; reusable as the plant of a controller-in-the-loop component.
tandem_add_core(tandem_kinematic_core
  src/kinematic_formation.cpp
)
