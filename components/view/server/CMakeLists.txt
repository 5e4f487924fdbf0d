# The view's WebSocket server: Boost.Beast (Debian's libboost1.81-dev, header-only here) over
# the core's protocol; serves the live page over HTTP on the same port.
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
add_library(tandem_view_server STATIC src/ws_server.cpp)
target_include_directories(tandem_view_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_view_server PUBLIC tandem_view_core Boost::headers Threads::Threads)
