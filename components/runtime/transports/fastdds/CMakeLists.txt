# The Fast DDS 2.9 transport backend: tandem_transport_fastdds (static), plus its tests.
#
# Code generation, all into this directory's build tree:
#   1. gen_fastdds.py wrap: a copy of idl/tandem_msgs.idl wrapped in `module tandem_fastdds`, so
#      fastddsgen's classes (tandem_fastdds::tandem::msg::X) never clash with the project's structs.
#   2. fastddsgen (one invocation; Java, ~1-2 s): classes and PubSubTypes of the wrapped copy.
#   3. gen_fastdds.py emit: converters project struct <-> fastddsgen class, the registry by wire
#      name ("tandem::msg::X"), and the knobs of qos/vendor/fastdds.json.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)

# The repository root, independent of which project includes this directory.
get_filename_component(fdds_repo_root ${CMAKE_CURRENT_SOURCE_DIR}/../../../.. ABSOLUTE)

set(fdds_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(fdds_idl_dir ${fdds_gen_root}/idl)
set(fdds_fastddsgen_dir ${fdds_gen_root}/fastddsgen)
set(fdds_glue_dir ${fdds_gen_root}/glue)
set(fdds_wrapped_idl ${fdds_idl_dir}/tandem_msgs_fastdds.idl)
set(fdds_codegen ${TANDEM_IDL_CODEGEN_DIR}/gen_fastdds.py)
set(fdds_knobs ${fdds_repo_root}/qos/vendor/fastdds.json)

add_custom_command(
  OUTPUT ${fdds_wrapped_idl}
  COMMAND Python3::Interpreter ${fdds_codegen} wrap ${TANDEM_IDL} ${fdds_wrapped_idl}
  DEPENDS ${TANDEM_IDL} ${fdds_codegen} ${TANDEM_IDL_CODEGEN_DIR}/idl_model.py
  COMMENT "Wrapping tandem_msgs.idl in module tandem_fastdds for fastddsgen"
  VERBATIM)

tandem_fastddsgen(${fdds_wrapped_idl} ${fdds_fastddsgen_dir} fdds_fastddsgen_outputs "Running fastddsgen on the wrapped IDL")

set(fdds_glue_outputs
  ${fdds_glue_dir}/tandem_fastdds_convert.hpp
  ${fdds_glue_dir}/tandem_fastdds_registry.hpp
  ${fdds_glue_dir}/tandem_fastdds_registry.cpp
  ${fdds_glue_dir}/tandem_fastdds_knobs.hpp)
add_custom_command(
  OUTPUT ${fdds_glue_outputs}
  COMMAND Python3::Interpreter ${fdds_codegen} emit ${TANDEM_IDL} tandem_msgs_fastdds ${fdds_knobs} ${fdds_glue_dir}
  DEPENDS ${TANDEM_IDL} ${fdds_codegen} ${TANDEM_IDL_CODEGEN_DIR}/idl_model.py ${fdds_knobs}
  COMMENT "Generating the Fast DDS converters, type registry and knobs"
  VERBATIM)

add_library(tandem_transport_fastdds STATIC
  src/fastdds_participant.cpp
  src/fastdds_endpoints.cpp
  src/fastdds_qos.cpp
  src/fastdds_security.cpp
  src/thread_id_cache.cpp
  ${fdds_glue_dir}/tandem_fastdds_registry.cpp
  ${fdds_fastddsgen_dir}/tandem_msgs_fastdds.cxx
  ${fdds_fastddsgen_dir}/tandem_msgs_fastddsPubSubTypes.cxx)
# Generated code and the backend's internal headers stay PRIVATE: no vendor header reaches a
# consumer of this library (components only ever see tandem/transport/transport.hpp).
target_include_directories(tandem_transport_fastdds PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${fdds_glue_dir}
  ${fdds_fastddsgen_dir}
  ${CMAKE_CURRENT_SOURCE_DIR}/../../transport/src)
target_compile_definitions(tandem_transport_fastdds PRIVATE TANDEM_HAVE_FASTDDS)
target_link_libraries(tandem_transport_fastdds PUBLIC tandem_transport_api PRIVATE fastrtps fastcdr $<BUILD_INTERFACE:tandem_ros2_types>)

# Tests of this backend (sources in tests/transport/fastdds_*). They reach into the backend's
# internals (converters, vendor QoS), so they get the private include directories through this
# test-only interface target.
if(TANDEM_BUILD_TESTS)
  tandem_dir_selected(transport fdds_tests_selected)
  if(fdds_tests_selected)
    include(${CMAKE_CURRENT_SOURCE_DIR}/tests.cmake)
  endif()
endif()
