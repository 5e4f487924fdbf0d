# DDS Security: the PKI and its checks (no DDS), the permissions plan, and the attack tests
# (real DDS, separate processes, both vendors: attacks.sh with security_probe).
find_package(OpenSSL REQUIRED)
find_package(CLI11 REQUIRED)
tandem_add_gtest(test_security
  SOURCES test_pki.cpp test_security_plan.cpp
  LIBS tandem_security tandem_app OpenSSL::Crypto
  LABELS security
  TIMEOUT 300)
target_compile_definitions(test_security PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE tandem_app CLI11::CLI11)

set(sec_env "TANDEM=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_BINARY_DIR=${PROJECT_BINARY_DIR};SECURITY_PROBE=$<TARGET_FILE:security_probe>")
foreach(vendor cyclonedds fastdds)
  if((vendor STREQUAL "cyclonedds" AND TANDEM_WITH_CYCLONEDDS) OR (vendor STREQUAL "fastdds" AND TANDEM_WITH_FASTDDS))
    add_test(NAME security.attacks_${vendor} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/attacks.sh ${vendor})
    set_tests_properties(security.attacks_${vendor} PROPERTIES ENVIRONMENT "${sec_env}" TIMEOUT 600
                         LABELS "security;integration" RUN_SERIAL TRUE)
  endif()
endforeach()
