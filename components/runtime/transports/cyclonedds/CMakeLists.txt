# The Cyclone DDS 0.10 transport backend: static library tandem_transport_cyclonedds.
#
# Build-tree only (never committed): idlc's C types (tandem_msgs.c/.h), the converters and type
# registry from idl/codegen/gen_cyclone.py, and the compiled-in qos/vendor/cyclonedds.xml.
# The generated directory is PRIVATE: idlc's tandem_msgs.h has the same name as fastddsgen's
# (dds-runtime.md A.3), and no public header of the project includes a Cyclone header.
find_package(CycloneDDS 0.10 QUIET)
if(NOT CycloneDDS_FOUND)
  message(FATAL_ERROR
    "TANDEM_WITH_CYCLONEDDS is ON but Cyclone DDS 0.10 was not found. Install the Debian packages "
    "cyclonedds-dev and cyclonedds-tools, or configure with -DTANDEM_WITH_CYCLONEDDS=OFF.")
endif()

# idlc -> ${CMAKE_CURRENT_BINARY_DIR}/tandem_msgs.{c,h}; the .c stays C (A.3). CMP0118 NEW is
# set at the top level, so the generated source is usable from the library below.
idlc_generate(TARGET tandem_cyclonedds_idl FILES ${TANDEM_IDL} WARNINGS no-implicit-extensibility)

set(cyc_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(cyc_types_cpp ${cyc_gen_dir}/cyclonedds_types_gen.cpp)
add_custom_command(
  OUTPUT ${cyc_types_cpp}
  COMMAND Python3::Interpreter ${TANDEM_IDL_CODEGEN_DIR}/gen_cyclone.py ${TANDEM_IDL} ${cyc_types_cpp}
  DEPENDS ${TANDEM_IDL} ${TANDEM_IDL_CODEGEN_DIR}/gen_cyclone.py ${TANDEM_IDL_CODEGEN_DIR}/idl_model.py
  COMMENT "Generating the Cyclone DDS converters from tandem_msgs.idl"
  VERBATIM)

# ROS 2's DDS names of the types (TopicSpec::foreign_type_name): idlc's keyless descriptors of
# the DDS IDL gen_ros2.py writes (tandem_msgs::msg::dds_::X_), and their table.
idlc_generate(TARGET tandem_cyclonedds_ros2_idl FILES ${TANDEM_ROS2_DDS_IDL} WARNINGS no-implicit-extensibility)
add_dependencies(tandem_cyclonedds_ros2_idl_generate tandem_ros2_gen)
set(cyc_ros2_cpp ${cyc_gen_dir}/cyclonedds_ros2_gen.cpp)
add_custom_command(
  OUTPUT ${cyc_ros2_cpp}
  COMMAND Python3::Interpreter ${TANDEM_IDL_CODEGEN_DIR}/gen_ros2.py cyclone-table ${TANDEM_IDL} tandem_msgs.h
          tandem_msgs_ros2_dds.h ${cyc_ros2_cpp}
  DEPENDS ${TANDEM_IDL} ${TANDEM_IDL_CODEGEN_DIR}/gen_ros2.py ${TANDEM_IDL_CODEGEN_DIR}/idl_model.py
  COMMENT "Generating the Cyclone DDS table of ROS 2 type names"
  VERBATIM)

# The vendor knobs file, compiled in (never read from the environment at run time).
set(cyc_vendor_xml ${PROJECT_SOURCE_DIR}/qos/vendor/cyclonedds.xml)
file(READ ${cyc_vendor_xml} TANDEM_CYCLONE_VENDOR_XML)
if(TANDEM_CYCLONE_VENDOR_XML MATCHES "\\)TCYC_XML")
  message(FATAL_ERROR "${cyc_vendor_xml} contains the raw-string delimiter )TCYC_XML")
endif()
set(TANDEM_CYCLONE_VENDOR_XML_REL "qos/vendor/cyclonedds.xml")
# tandem's own Cyclone knobs (qos/vendor/cyclonedds.json), strict: every key present, no other.
set(cyc_knobs_json ${PROJECT_SOURCE_DIR}/qos/vendor/cyclonedds.json)
file(READ ${cyc_knobs_json} cyc_knobs)
string(JSON cyc_knob_count ERROR_VARIABLE cyc_json_error LENGTH "${cyc_knobs}")
if(cyc_json_error)
  message(FATAL_ERROR "qos/vendor/cyclonedds.json: ${cyc_json_error}")
endif()
set(cyc_knob_keys _comment shared_memory shm_log_level)
math(EXPR cyc_last "${cyc_knob_count} - 1")
foreach(i RANGE ${cyc_last})
  string(JSON key MEMBER "${cyc_knobs}" ${i})
  if(NOT key IN_LIST cyc_knob_keys)
    message(FATAL_ERROR "qos/vendor/cyclonedds.json: unknown key '${key}' (known: ${cyc_knob_keys})")
  endif()
endforeach()
foreach(key shared_memory shm_log_level)
  string(JSON value ERROR_VARIABLE cyc_json_error GET "${cyc_knobs}" ${key})
  if(cyc_json_error)
    message(FATAL_ERROR "qos/vendor/cyclonedds.json: missing key '${key}'")
  endif()
  set(cyc_knob_${key} "${value}")
endforeach()
if(NOT cyc_knob_shared_memory MATCHES "^(off|same_host)$")
  message(FATAL_ERROR "qos/vendor/cyclonedds.json: shared_memory '${cyc_knob_shared_memory}' is not off or same_host")
endif()
if(NOT cyc_knob_shm_log_level MATCHES "^(off|fatal|error|warn|info|debug|verbose)$")
  message(FATAL_ERROR "qos/vendor/cyclonedds.json: shm_log_level '${cyc_knob_shm_log_level}' is not one of off, fatal, "
                      "error, warn, info, debug, verbose")
endif()
if(cyc_knob_shared_memory STREQUAL "same_host")
  set(TANDEM_CYCLONE_SHM_DEFAULT_ON true)
else()
  set(TANDEM_CYCLONE_SHM_DEFAULT_ON false)
endif()
set(TANDEM_CYCLONE_SHM_LOG_LEVEL "${cyc_knob_shm_log_level}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cyc_knobs_json})
configure_file(src/cyclonedds_vendor_xml.hpp.in ${cyc_gen_dir}/cyclonedds_vendor_xml.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cyc_vendor_xml})

add_library(tandem_transport_cyclonedds STATIC
  src/cyclonedds_participant.cpp
  src/cyclonedds_domain.cpp
  src/cyclonedds_qos.cpp
  src/cyclonedds_security.cpp
  src/cyclonedds_shm.cpp
  ${cyc_types_cpp}
  ${cyc_ros2_cpp})
target_include_directories(tandem_transport_cyclonedds
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src
    ${cyc_gen_dir}
    ${CMAKE_CURRENT_SOURCE_DIR}/../../transport/src)  # backends.hpp
# tandem_cyclonedds_idl brings tandem_msgs.c (compiled here, once) and its include directory;
# the installed archive holds it, so the installed target does not name it.
target_link_libraries(tandem_transport_cyclonedds
  PUBLIC tandem_transport_api CycloneDDS::ddsc
  PRIVATE $<BUILD_INTERFACE:tandem_cyclonedds_idl> $<BUILD_INTERFACE:tandem_cyclonedds_ros2_idl>)
# Consumers (tandem_transport) see make_cyclonedds_participant in backends.hpp.
target_compile_definitions(tandem_transport_cyclonedds PUBLIC TANDEM_HAVE_CYCLONEDDS)

# The backend's own tests (sources in tests/transport/cyclonedds_*), registered here rather than
# in tests/transport/CMakeLists.txt (the shared conformance suite): they reach into the backend's
# internals. Label "transport".
tandem_dir_selected(transport cyc_tests_selected)
if(TANDEM_BUILD_TESTS AND cyc_tests_selected)
  # This directory is configured before the top level calls find_package(GTest) and
  # enable_testing(). Without testing enabled in the parents (components/, components/runtime/)
  # ctest never reaches this directory's CTestTestfile, so the gtest include files are moved to
  # the top-level directory (end of this file): registered exactly once, whichever directories
  # have testing enabled.
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(cyc_tests ${PROJECT_SOURCE_DIR}/tests/transport)
  # White-box access for the backend's own tests: its internal headers and generated types.
  add_library(tandem_transport_cyclonedds_internal INTERFACE)
  target_include_directories(tandem_transport_cyclonedds_internal INTERFACE
    ${CMAKE_CURRENT_SOURCE_DIR}/src ${cyc_gen_dir} ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../../transport/src)
  target_link_libraries(tandem_transport_cyclonedds_internal INTERFACE tandem_transport_cyclonedds)

  # A helper process for the multi-process tests (pub/sub of every topic, discovery mesh).
  add_executable(cyclonedds_probe ${cyc_tests}/cyclonedds_probe.cpp)
  target_link_libraries(cyclonedds_probe PRIVATE tandem_transport_cyclonedds_internal tandem_test_support)

  tandem_add_gtest(cyclonedds_backend_test
    SOURCES
      ${cyc_tests}/cyclonedds_convert_test.cpp
      ${cyc_tests}/cyclonedds_qos_test.cpp
      ${cyc_tests}/cyclonedds_pubsub_test.cpp
      ${cyc_tests}/cyclonedds_domain_test.cpp
      ${cyc_tests}/cyclonedds_process_test.cpp
    LIBS tandem_transport_cyclonedds_internal
    LABELS transport
    TIMEOUT 120)
  target_compile_definitions(cyclonedds_backend_test PRIVATE
    TANDEM_CYCLONEDDS_PROBE="$<TARGET_FILE:cyclonedds_probe>")
  add_dependencies(cyclonedds_backend_test cyclonedds_probe)

  # Discovery against a Fast DDS participant pinned the way the Fast backend pins it, in one
  # executable with Cyclone (dds-runtime.md A.3). Built whenever Fast DDS is installed.
  find_package(fastrtps QUIET)
  if(fastrtps_FOUND)
    tandem_add_gtest(cyclonedds_fastdds_discovery_test
      SOURCES ${cyc_tests}/cyclonedds_fastdds_discovery_test.cpp
      LIBS tandem_transport_cyclonedds_internal fastrtps fastcdr
      LABELS transport
      TIMEOUT 60)
  endif()
endif()

if(TANDEM_BUILD_TESTS AND cyc_tests_selected)
  get_property(cyc_test_includes DIRECTORY PROPERTY TEST_INCLUDE_FILES)
  set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES "")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${cyc_test_includes})
endif()
