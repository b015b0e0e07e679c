# hal/host: the hosted parts of the HAL (qsmf::hal_host): the candump log reader and writer, the
# escaping of control bytes that every text reader's messages use (text_escape.hpp), the DBC
# reader and writer, the samples of a DBC signal in a log, qsmf's frames as DBC messages. They use
# the hosted C++ library (std::string, streams), so they stay out of the freestanding hal/include
# tree that firmware compiles.
add_library(qsmf_hal_host STATIC
  src/candump_log.cpp
  src/text_escape.cpp
  src/dbc.cpp
  src/dbc_log.cpp
  src/protocol_dbc.cpp)
add_library(qsmf::hal_host ALIAS qsmf_hal_host)
target_include_directories(qsmf_hal_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_hal_host PUBLIC qsmf::hal PRIVATE qsmf::warnings)
target_compile_features(qsmf_hal_host PUBLIC cxx_std_20)
# Position-independent: the Python module (tools/python) links it into a shared object.
set_target_properties(qsmf_hal_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
qsmf_install_library(qsmf_hal_host HOST)
