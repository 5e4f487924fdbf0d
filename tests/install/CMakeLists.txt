# The installed program on its own (tests/install/install.sh): `cmake --install` into a
# temporary prefix, then runs, `tandem info` and `tandem report` with the checkout hidden.
set(install_vendors "")
if(TANDEM_WITH_CYCLONEDDS)
  list(APPEND install_vendors cyclonedds)
endif()
if(TANDEM_WITH_FASTDDS)
  list(APPEND install_vendors fastdds)
endif()
string(REPLACE ";" " " install_vendors "${install_vendors}")
add_test(NAME install.prefix_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh)
# The install step copies the tandem executable: the test needs it built (as every test here).
set_tests_properties(install.prefix_run PROPERTIES LABELS "install" TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};TANDEM_VENDORS=${install_vendors}")

# The Debian package (tests/install/package.sh): cpack, apt-get install, the three-host
# lock-step run from the installed files on network-namespace hosts, digests equal to the
# installed program's in-process run, then dpkg -r leaves nothing behind. Skipped (exit 77,
# with the reason) where it cannot install packages or make namespaces.
add_test(NAME install.deb_three_hosts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package.sh)
set_tests_properties(install.deb_three_hosts PROPERTIES LABELS "install" TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
  ENVIRONMENT "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR};CPACK_COMMAND=${CMAKE_CPACK_COMMAND};TANDEM_VENDORS=${install_vendors}")

# An outside application (tests/install/find_package.sh): examples/obstacle_source and a check
# of every installed header built with find_package(tandem) against a `cmake --install` prefix,
# the checkout hidden; the example injects a track into the installed tandem's async run on
# each vendor, whose summary names the detection of the example's source.
add_test(NAME install.find_package_obstacle_source COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package.sh)
set_tests_properties(install.find_package_obstacle_source PROPERTIES LABELS "install" TIMEOUT 600 RUN_SERIAL TRUE
  ENVIRONMENT "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};TANDEM_VENDORS=${install_vendors}")
