# Cable and payload core (cable-payload-model.md): two chains of point masses and a shared
# payload, RK4 at 1 ms, coupled to the vehicles through exchanged joint states. Pure: Eigen,
# nlohmann-json and the shared header-only laws only; no DDS, no wall clock.
tandem_add_core(tandem_cable_core
  src/cable_params.cpp
  src/cable_state.cpp
  src/cable_model.cpp
  src/cable_initial_states.cpp
)
target_link_libraries(tandem_cable_core PUBLIC tandem_common)
