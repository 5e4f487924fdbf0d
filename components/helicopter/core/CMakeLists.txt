# Helicopter core: the Gavrilets X-Cell .60 model (helicopter-model.md), its ground contact,
# hook-spring load coupling and wind, the trim solver, and the 500 Hz adaptation stage.
# Middleware-free: Eigen, nlohmann-json and the shared header-only laws (tandem_common).
tandem_add_core(tandem_helicopter_core
  src/params.cpp
  src/inflow.cpp
  src/model.cpp
  src/trim.cpp
  src/adaptation.cpp
  src/authority.cpp)
target_link_libraries(tandem_helicopter_core PUBLIC tandem_common)
# Where the shipped default parameter files live (tests and shells read them from here).
target_compile_definitions(tandem_helicopter_core PUBLIC
  TANDEM_HELICOPTER_PARAMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/params")
