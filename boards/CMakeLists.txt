# boards: what runs on a target. boards/linux is the SocketCAN node (host builds); the Cortex-M
# firmware is built by boards/firmware.cmake in a cross build (QSMF_HOST=OFF with
# cmake/arm-none-eabi.cmake), which the host build drives through boards/firmware_superbuild.cmake
# so that its ctest builds and runs the firmware under qemu.
if(QSMF_HOST)
  add_subdirectory(linux)
  # The firmware cross builds are for qsmf's own tests: not when qsmf is a subproject.
  if(QSMF_TOP_LEVEL)
    include(firmware_superbuild.cmake)
  endif()
elseif(CMAKE_CROSSCOMPILING AND QSMF_TOP_LEVEL AND DEFINED QSMF_MCU)
  include(firmware.cmake)
endif()
