# An outside application built against an installed tandem:
#   cmake -S examples/state_reader -B build-reader -DCMAKE_PREFIX_PATH=<tandem's prefix>
# (no CMAKE_PREFIX_PATH for the Debian package: /usr is searched by default).
cmake_minimum_required(VERSION 3.22)
project(state_reader LANGUAGES CXX)
find_package(tandem 0.1 CONFIG REQUIRED COMPONENTS transport)
add_executable(state_reader state_reader.cpp)
target_link_libraries(state_reader PRIVATE tandem::transport)
