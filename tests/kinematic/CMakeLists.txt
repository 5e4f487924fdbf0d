# Kinematic vehicle core tests (label "core").
tandem_add_gtest(test_kinematic_core
  SOURCES test_kinematic_formation.cpp
  LIBS tandem_kinematic_core
  LABELS core
  TIMEOUT 60)
