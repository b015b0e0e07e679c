# hal: CAN frame type, sensor codecs and the wire protocol (freestanding); hal/host, the hosted
# candump log library, and hal/linux, the SocketCAN backend (host only).

# qsmf::hal: header-only and freestanding like the core (only <stdint.h>/<stddef.h>; no
# libstdc++ header, no heap, no exceptions). tests/hal/freestanding proves it header by header.
add_library(qsmf_hal INTERFACE)
add_library(qsmf::hal ALIAS qsmf_hal)
target_include_directories(qsmf_hal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_hal INTERFACE qsmf::core)
target_compile_features(qsmf_hal INTERFACE cxx_std_20)
qsmf_install_library(qsmf_hal)
# The wire protocol for other tools (a DBC for CAN tools, the document it is made from).
qsmf_install_data(qsmf.dbc PROTOCOL.md DESTINATION . COMPONENT dev)

if(QSMF_HOST)
  add_subdirectory(host)   # qsmf::hal_host: candump logs and DBC files (hosted C++)
  add_subdirectory(linux)  # qsmf::hal_linux: the SocketCAN backend
endif()
