add_subdirectory(support)
set(tandem_test_dirs
  common
  helicopter
  cable
  controller
  kinematic
  transport
  interop
  components
  external
  bench
  integration
  recorder
  security
  report
  install
  house
  ros2
  view
  fuzz
)
foreach(dir IN LISTS tandem_test_dirs)
  tandem_dir_selected(${dir} selected)
  if(selected AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Everything `ctest -L 'core|components'` runs (tandem_add_gtest and tests/recorder list it).
get_property(tier_binaries GLOBAL PROPERTY TANDEM_TIER_BINARIES)
add_custom_target(tests_core_components)
if(tier_binaries)
  add_dependencies(tests_core_components ${tier_binaries})
endif()
