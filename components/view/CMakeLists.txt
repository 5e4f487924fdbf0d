# The live view: a Foxglove WebSocket (foxglove.websocket.v1) server. The core (protocol
# messages, per-client queue, decimation, scene) knows neither DDS nor sockets; the server shell
# is Boost.Beast; the DDS and MCAP sources feeding it are in the `tandem view` verb.
add_subdirectory(core)
add_subdirectory(server)
