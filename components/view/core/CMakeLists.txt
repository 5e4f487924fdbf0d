# The view's pure core: foxglove.websocket.v1 messages, the byte-bounded per-client queue,
# the client tracks of --allow-publish,
# per-channel decimation and the foxglove.SceneUpdate builder (no DDS, no sockets, no clock).
tandem_add_core(tandem_view_core
  src/protocol.cpp
  src/client_queue.cpp
  src/scene.cpp
  src/client_tracks.cpp)
# Client tracks (--allow-publish): the track files' strict JSON reader and the controller's check.
target_link_libraries(tandem_view_core PUBLIC tandem_msgs tandem_obstacles_core tandem_controller_core)
