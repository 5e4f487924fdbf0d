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

# ROS 2's view of the types (idl/codegen/gen_ros2.py): the bridge's table (tandem/ros2/ros2_types.hpp,
# middleware-free), the DDS IDL the vendor backends register the foreign names from, and the
# interface package tandem_msgs (.msg, package.xml, CMakeLists.txt) a ROS 2 user builds with colcon.
set(ros2_gen_dir ${PROJECT_BINARY_DIR}/generated/ros2)
set(ros2_types_hpp ${ros2_gen_dir}/tandem/ros2/ros2_types.hpp)
set(TANDEM_ROS2_DDS_IDL ${ros2_gen_dir}/tandem_msgs_ros2_dds.idl CACHE INTERNAL "")
set(TANDEM_ROS2_PACKAGE_DIR ${ros2_gen_dir}/tandem_msgs CACHE INTERNAL "")
set(ros2_gen ${CMAKE_CURRENT_SOURCE_DIR}/codegen/gen_ros2.py)
set(ros2_deps ${TANDEM_IDL} ${TANDEM_TOPICS_JSON} ${ros2_gen} ${CMAKE_CURRENT_SOURCE_DIR}/codegen/idl_model.py)
add_custom_command(
  OUTPUT ${ros2_types_hpp} ${TANDEM_ROS2_DDS_IDL} ${TANDEM_ROS2_PACKAGE_DIR}/package.xml
  COMMAND Python3::Interpreter ${ros2_gen} header ${TANDEM_IDL} ${TANDEM_TOPICS_JSON} ${ros2_types_hpp}
  COMMAND Python3::Interpreter ${ros2_gen} dds-idl ${TANDEM_IDL} ${TANDEM_ROS2_DDS_IDL}
  COMMAND Python3::Interpreter ${ros2_gen} package ${TANDEM_IDL} ${TANDEM_TOPICS_JSON} ${TANDEM_ROS2_PACKAGE_DIR}
  DEPENDS ${ros2_deps}
  COMMENT "Generating ROS 2's view of the types (tandem_msgs) from tandem_msgs.idl and topics.json"
  VERBATIM)
add_custom_target(tandem_ros2_gen ALL DEPENDS ${ros2_types_hpp} ${TANDEM_ROS2_DDS_IDL} ${TANDEM_ROS2_PACKAGE_DIR}/package.xml)
add_library(tandem_ros2_types INTERFACE)
add_dependencies(tandem_ros2_types tandem_ros2_gen)
target_include_directories(tandem_ros2_types INTERFACE ${ros2_gen_dir})
