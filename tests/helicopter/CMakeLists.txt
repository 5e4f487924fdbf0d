tandem_add_gtest(test_helicopter_core
  SOURCES test_params.cpp test_model.cpp test_trim.cpp test_adaptation.cpp test_closed_loop.cpp test_position_hold.cpp
    test_authority.cpp
  LIBS tandem_helicopter_core
  LABELS core
  TIMEOUT 120)
tandem_add_benchmark(bench_helicopter_step
  SOURCES bench_helicopter_step.cpp
  LIBS tandem_helicopter_core)
# The strong-wind trim table of docs/strong-wind.md (a tool, not a test): cable equilibrium in
# wind + each vehicle's trim + what the adaptation stage must command there.
add_executable(tandem_strong_wind_trim strong_wind_trim.cpp)
target_link_libraries(tandem_strong_wind_trim PRIVATE tandem_helicopter_core tandem_cable_core)
target_compile_definitions(tandem_strong_wind_trim PRIVATE
  TANDEM_CABLE_PARAMS_FILE="${PROJECT_SOURCE_DIR}/components/cable/core/params/table1.json")
