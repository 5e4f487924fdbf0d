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
    # A secured 2 s lock-step run (one process per component) shares the domain (RUN=1). Every
    # wait of the test is bounded and names the party it waits for.
    add_test(NAME security.attacks_${vendor} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/attacks.sh ${vendor})
    set_tests_properties(security.attacks_${vendor} PROPERTIES ENVIRONMENT "${sec_env};RUN=1" TIMEOUT 600
                         LABELS "security;integration" RUN_SERIAL TRUE)
  endif()
endforeach()

# Secured lock-step runs: every component's per-step digests equal the unsecured in-process
# reference (the integration tests' digest5s.reference_local fixture). One process per component
# on every vendor and mixed, and two processes (physics | control) on Fast DDS and mixed.
# Fast DDS 2.9.1 secured one process per component gets past start-up because SPDP goes by
# unicast only when there are peers (fastdds_participant.cpp, pin_discovery). The measured
# stability of these runs is in docs/security.md.
set(it_dir ${PROJECT_SOURCE_DIR}/tests/integration)
set(here ../tests/security)  # digest_run.sh takes deployments relative to deploy/
set(secured_runs "")
if(TANDEM_WITH_CYCLONEDDS)
  list(APPEND secured_runs "per_component_cyclonedds:launch:per-component.json:cyclonedds:")
endif()
if(TANDEM_WITH_FASTDDS)
  list(APPEND secured_runs "two_process_fastdds:launch:${here}/two-process-fastdds.json:fastdds:"
                           "per_component_fastdds:launch:per-component.json:fastdds:")
endif()
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  list(APPEND secured_runs "two_process_mixed:launch:${here}/two-process-mixed.json:cyclonedds:"
                           "mixed_vendor:launch:mixed-vendor.json:cyclonedds:")
endif()
foreach(r IN LISTS secured_runs)
  string(REPLACE ":" ";" parts "${r}")
  list(GET parts 0 pname)
  list(GET parts 1 how)
  list(GET parts 2 deploy)
  list(GET parts 3 dds)
  list(LENGTH parts n)
  set(label "")
  if(n GREATER 4)
    list(GET parts 4 label)
  endif()
  add_test(NAME security.digest5s_${pname} COMMAND ${it_dir}/digest_run.sh ${pname} ${how} ${deploy} ${dds})
  set_tests_properties(security.digest5s_${pname} PROPERTIES ENVIRONMENT "${sec_env};DURATION=5;SECURE=1" TIMEOUT 900
                       LABELS "security;integration;${label}" RUN_SERIAL TRUE FIXTURES_REQUIRED digest_ref_5)
endforeach()

# Encrypted traffic across the vendors in both directions, and the handshake-order workaround.
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  add_test(NAME security.mixed_vendor_handshake COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mixed_handshake.sh)
  set_tests_properties(security.mixed_vendor_handshake PROPERTIES ENVIRONMENT "${sec_env}" TIMEOUT 600
                       LABELS "security;integration;interop" RUN_SERIAL TRUE)
endif()

# Three network-namespace hosts (tests/integration/three_hosts.sh), secured: digests equal the
# in-process reference. Skipped (77) only where namespaces cannot be made.
foreach(v cyclonedds fastdds)
  if((v STREQUAL "cyclonedds" AND TANDEM_WITH_CYCLONEDDS) OR (v STREQUAL "fastdds" AND TANDEM_WITH_FASTDDS))
    add_test(NAME security.hosts5s_digest_${v} COMMAND ${it_dir}/three_hosts.sh digest ${v} ${v} ${v})
    set_tests_properties(security.hosts5s_digest_${v} PROPERTIES ENVIRONMENT "${sec_env};DURATION=5;SECURE=1"
                         TIMEOUT 600 LABELS "security;integration;hosts" RUN_SERIAL TRUE
                         FIXTURES_REQUIRED digest_ref_5 SKIP_RETURN_CODE 77)
  endif()
endforeach()
if(TANDEM_WITH_FASTDDS AND TANDEM_WITH_CYCLONEDDS)
  add_test(NAME security.hosts5s_digest_mixed COMMAND ${it_dir}/three_hosts.sh digest fastdds cyclonedds cyclonedds)
  set_tests_properties(security.hosts5s_digest_mixed PROPERTIES ENVIRONMENT "${sec_env};DURATION=5;SECURE=1"
                       TIMEOUT 600 LABELS "security;integration;hosts" RUN_SERIAL TRUE
                       FIXTURES_REQUIRED digest_ref_5 SKIP_RETURN_CODE 77)
endif()

# Helicopter 1 may write only its own vehicle state: tandem/vehicle_state is partitioned by key and
# the permissions grant each helicopter its own partition (partition_attack.sh), on each vendor;
# and the outside tools with identities of their own.
foreach(v cyclonedds fastdds)
  if((v STREQUAL "cyclonedds" AND TANDEM_WITH_CYCLONEDDS) OR (v STREQUAL "fastdds" AND TANDEM_WITH_FASTDDS))
    add_test(NAME security.partition_attack_${v} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/partition_attack.sh ${v})
    set_tests_properties(security.partition_attack_${v} PROPERTIES ENVIRONMENT "${sec_env}" TIMEOUT 600
                         LABELS "security;integration" RUN_SERIAL TRUE)
    # tandem inject --secure and tandem record --secure in a secured async run (secure_tools.sh).
    add_test(NAME security.secure_tools_${v} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/secure_tools.sh ${v})
    set_tests_properties(security.secure_tools_${v} PROPERTIES ENVIRONMENT "${sec_env}" TIMEOUT 600
                         LABELS "security;integration;recorder" RUN_SERIAL TRUE)
  endif()
endforeach()
