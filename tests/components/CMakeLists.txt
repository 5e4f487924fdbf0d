tandem_add_gtest(test_components
  SOURCES test_schedule.cpp test_scenario_errors.cpp test_deployment_errors.cpp test_executor.cpp test_process_probe.cpp test_async_executor.cpp test_track_file.cpp test_shells.cpp test_monitor.cpp test_campaign.cpp test_async_counts.cpp
  LIBS tandem_app
  LABELS components
  TIMEOUT 300)
