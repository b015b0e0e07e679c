# hal: CAN frame type, sensor codecs and the wire protocol (freestanding), and hal/linux, the
# SocketCAN backend (host only).
if(QSMF_HOST)
  add_subdirectory(linux)
endif()
