# boards/linux: qsmf-node, the SocketCAN node. qsmf_node_lib holds the config parser and the node
# logic (no I/O) so the tests drive exactly the code the executable runs.
add_library(qsmf_node_lib STATIC src/config.cpp src/node.cpp src/channel_samples.cpp src/emit_dbc.cpp
                          src/learned_config.cpp
                          src/service.cpp)
add_library(qsmf::node_lib ALIAS qsmf_node_lib)
target_include_directories(qsmf_node_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(qsmf_node_lib PUBLIC qsmf::hal PRIVATE qsmf::hal_host qsmf::warnings)
# Position-independent: the Python module (tools/python, qsmf.decode) links it into a shared object.
set_target_properties(qsmf_node_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(qsmf-node src/main.cpp)
target_link_libraries(qsmf-node PRIVATE qsmf_node_lib qsmf::hal_host qsmf::hal_linux qsmf::program
                      qsmf::warnings)

# Installed as a service (the tools package): the man page (--help plus man/qsmf-node.h2m), the
# example config in /etc/qsmf and the systemd template unit qsmf-node@<interface>.service.
qsmf_install_program(qsmf-node NAME "filter CAN sensor frames from SocketCAN with the quadratic sliding mode filter"
                     INCLUDE man/qsmf-node.h2m)
qsmf_install_system_file(qsmf-node.example.conf KIND etc)
qsmf_install_system_file(systemd/qsmf-node@.service.in KIND systemd RENAME qsmf-node@.service CONFIGURE)
