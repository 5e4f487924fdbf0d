# The project's own message structs, generated from the IDL into the build tree.
set(TANDEM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/tandem_msgs.idl CACHE INTERNAL "")
set(TANDEM_TOPICS_JSON ${CMAKE_CURRENT_SOURCE_DIR}/topics.json CACHE INTERNAL "")
set(TANDEM_IDL_CODEGEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/codegen CACHE INTERNAL "")
set(gen_dir ${PROJECT_BINARY_DIR}/generated/msgs)
set(msgs_hpp ${gen_dir}/tandem/msg/messages.hpp)
add_custom_command(
  OUTPUT ${msgs_hpp}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/codegen/gen_cpp_types.py ${TANDEM_IDL} ${msgs_hpp}
  DEPENDS ${TANDEM_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/gen_cpp_types.py ${CMAKE_CURRENT_SOURCE_DIR}/codegen/idl_model.py
  COMMENT "Generating the project's message structs from tandem_msgs.idl"
  VERBATIM)
add_custom_target(tandem_msgs_gen DEPENDS ${msgs_hpp})
add_library(tandem_msgs INTERFACE)
add_dependencies(tandem_msgs tandem_msgs_gen)
# Installed for outside applications (cmake/TandemExport.cmake): include/tandem/msg/messages.hpp.
target_include_directories(tandem_msgs INTERFACE $<BUILD_INTERFACE:${gen_dir}> $<INSTALL_INTERFACE:include>)
# The structs use defaulted comparison operators.
target_compile_features(tandem_msgs INTERFACE cxx_std_20)
