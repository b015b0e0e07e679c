# boards/linux: qsmf-node, the SocketCAN node. qsmf_node_lib holds the config parser and the node
# logic (no I/O) so the tests drive exactly the code the executable runs.
add_library(qsmf_node_lib STATIC src/config.cpp src/node.cpp src/channel_samples.cpp src/emit_dbc.cpp)
add_library(qsmf::node_lib ALIAS qsmf_node_lib)
target_include_directories(qsmf_node_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(qsmf_node_lib PUBLIC qsmf::hal PRIVATE qsmf::hal_host qsmf::warnings)

add_executable(qsmf-node src/main.cpp)
target_link_libraries(qsmf-node PRIVATE qsmf_node_lib qsmf::hal_host qsmf::hal_linux qsmf::warnings)
