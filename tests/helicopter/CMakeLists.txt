tandem_add_gtest(test_helicopter_core
  SOURCES test_params.cpp test_model.cpp test_trim.cpp test_adaptation.cpp test_closed_loop.cpp test_position_hold.cpp
  LIBS tandem_helicopter_core
  LABELS core
  TIMEOUT 120)
tandem_add_benchmark(bench_helicopter_step
  SOURCES bench_helicopter_step.cpp
  LIBS tandem_helicopter_core)
