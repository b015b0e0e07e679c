# hal/linux: the SocketCAN backend (qsmf::hal_linux). Host only: it includes Linux headers, and
# links the freestanding qsmf::hal for the frame type and identifiers.
add_library(qsmf_hal_linux STATIC src/socketcan.cpp)
add_library(qsmf::hal_linux ALIAS qsmf_hal_linux)
target_include_directories(qsmf_hal_linux PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_hal_linux PUBLIC qsmf::hal PRIVATE qsmf::warnings)
target_compile_features(qsmf_hal_linux PUBLIC cxx_std_20)
qsmf_install_library(qsmf_hal_linux HOST)
