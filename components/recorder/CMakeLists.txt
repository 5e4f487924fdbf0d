# The recorder: an MCAP core that knows bytes, schemas and channels (no DDS, no clock), and the
# recorder component shell that feeds it raw samples from the transport.
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/component/CMakeLists.txt)
  add_subdirectory(component)
endif()
