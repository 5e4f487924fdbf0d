# An outside application built against an installed tandem:
#   cmake -S examples/obstacle_source -B build-example -DCMAKE_PREFIX_PATH=<tandem's prefix>
# (no CMAKE_PREFIX_PATH for the Debian package: /usr is searched by default).
cmake_minimum_required(VERSION 3.22)
project(obstacle_source LANGUAGES CXX)
find_package(tandem 0.1 CONFIG REQUIRED COMPONENTS transport)
add_executable(obstacle_source obstacle_source.cpp)
target_link_libraries(obstacle_source PRIVATE tandem::transport)
