# MCAP writer, reader and recover (specs/recording.md). Links Debian's liblz4 and libzstd.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TANDEM_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(TANDEM_ZSTD REQUIRED IMPORTED_TARGET libzstd)
tandem_add_core(tandem_recorder_core
  src/compression.cpp
  src/mcap_writer.cpp
  src/mcap_reader.cpp)
target_link_libraries(tandem_recorder_core PRIVATE PkgConfig::TANDEM_LZ4 PkgConfig::TANDEM_ZSTD)
