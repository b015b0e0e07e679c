# boards: what runs on a target. boards/linux is the SocketCAN node (host builds); the Cortex-M
# firmware is built by boards/firmware.cmake in a cross build (QSMF_HOST=OFF with
# cmake/arm-none-eabi.cmake), which the host build drives through boards/firmware_superbuild.cmake
# so that its ctest builds and runs the firmware under qemu.
if(QSMF_HOST)
  add_subdirectory(linux)
  # The firmware cross builds are for qsmf's own tests: not when qsmf is a subproject, nor in
  # the arm64 Linux build (its tests are the node's and the tools', tests/arm64).
  if(QSMF_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
    include(firmware_superbuild.cmake)
  endif()
elseif(CMAKE_CROSSCOMPILING AND QSMF_TOP_LEVEL AND DEFINED QSMF_MCU)
  include(firmware.cmake)
endif()
