# MCAP writer, reader and recover (specs/recording.md). Links Debian's liblz4 and libzstd.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TANDEM_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(TANDEM_ZSTD REQUIRED IMPORTED_TARGET libzstd)
tandem_add_core(tandem_recorder_core
  src/compression.cpp
  src/mcap_writer.cpp
  src/mcap_reader.cpp
  src/recording.cpp)
target_link_libraries(tandem_recorder_core PRIVATE PkgConfig::TANDEM_LZ4 PkgConfig::TANDEM_ZSTD)

# The omgidl schema texts of the topic types, generated from the IDL at build time.
set(rec_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${rec_gen}/tandem/recorder/schemas.hpp
  COMMAND Python3::Interpreter ${TANDEM_IDL_CODEGEN_DIR}/gen_mcap_schemas.py ${TANDEM_IDL} ${rec_gen}/tandem/recorder/schemas.hpp
  DEPENDS ${TANDEM_IDL} ${TANDEM_IDL_CODEGEN_DIR}/gen_mcap_schemas.py ${TANDEM_IDL_CODEGEN_DIR}/idl_model.py
  COMMENT "Generating the MCAP omgidl schema texts from tandem_msgs.idl"
  VERBATIM)
add_custom_target(tandem_recorder_schemas DEPENDS ${rec_gen}/tandem/recorder/schemas.hpp)
add_dependencies(tandem_recorder_core tandem_recorder_schemas)
target_include_directories(tandem_recorder_core PUBLIC ${rec_gen})
