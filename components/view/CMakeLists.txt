# The live view: a Foxglove WebSocket (foxglove.websocket.v1) server. The core (protocol
# messages, per-client queue, decimation, scene) knows neither DDS nor sockets; the server shell
# is Boost.Beast; the DDS and MCAP sources feeding it are in the `tandem view` verb.
add_subdirectory(core)
add_subdirectory(server)

# The live page, installed beside the report (<prefix>/share/tandem/view/page, where tandem view
# looks: the report's directory's sibling), with the three.js that `npm ci` put in node_modules.
if(DEFINED tandem_data_dest)
  set(view_page_dest ${tandem_data_dest}/view/page)
else()
  set(view_page_dest share/tandem/view/page)
endif()
install(FILES page/index.html page/live.js page/package.json page/package-lock.json DESTINATION ${view_page_dest})
install(DIRECTORY page/node_modules/three/build DESTINATION ${view_page_dest}/node_modules/three OPTIONAL)
