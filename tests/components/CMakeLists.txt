# The executors and the membership protocol on the in-process transport (no component of the app).
tandem_add_gtest(test_executors
  SOURCES test_schedule.cpp test_executor.cpp test_process_probe.cpp test_async_executor.cpp
  LIBS tandem_executors tandem_transport
  LABELS components
  TIMEOUT 300)

tandem_add_gtest(test_components
  SOURCES test_scenario_errors.cpp test_deployment_errors.cpp test_track_file.cpp test_shells.cpp test_monitor.cpp test_campaign.cpp test_async_counts.cpp
    test_run_plan.cpp test_data_dir.cpp test_bounded_close.cpp
  LIBS tandem_app
  LABELS components
  TIMEOUT 300)
