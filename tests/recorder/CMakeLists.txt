# Recorder tests: the MCAP core (label "core").
tandem_add_gtest(test_recorder_core
  SOURCES test_mcap_core.cpp
  LIBS tandem_recorder_core
  LABELS core
  TIMEOUT 300)
