# The report (components/report, Node): the reader's error cases on synthetic recordings, and
# the report of a short real run's recording opened in headless Chromium.
set(report_dir ${PROJECT_SOURCE_DIR}/components/report)
add_test(NAME report_reader COMMAND node --test ${report_dir}/test/recording.test.mjs ${report_dir}/test/reproduction.test.mjs)
set_tests_properties(report_reader PROPERTIES LABELS "report" TIMEOUT 300)

add_test(NAME report_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh)
set_tests_properties(report_browser PROPERTIES LABELS "report;integration" TIMEOUT 900 RUN_SERIAL TRUE
  ENVIRONMENT "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}"
  SKIP_RETURN_CODE 77)

# The report's figures from a real run's recording against the same run's summary.json.
add_test(NAME report_agreement COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_agreement.sh)
set_tests_properties(report_agreement PROPERTIES LABELS "report;integration" TIMEOUT 900
  ENVIRONMENT "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR}")
