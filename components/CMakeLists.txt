# Each area adds itself here. Cores are middleware-free (tandem_add_core); shells and the
# runtime link the transport.
set(tandem_component_dirs
  common
  runtime
  helicopter/core
  cable/core
  controller/core
  kinematic/core
  obstacles/core
  scenario
  recorder
  ros2_bridge
  view
  shells
  security
  app
)
foreach(dir IN LISTS tandem_component_dirs)
  tandem_dir_selected(${dir} selected)
  if(selected AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
