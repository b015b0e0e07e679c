# boards: what runs on a target. boards/linux is the SocketCAN node; the Cortex-M firmware is
# built by boards/firmware.cmake through the arm-none-eabi toolchain (see the boards issue).
add_subdirectory(linux)
