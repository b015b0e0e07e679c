# The host build drives the firmware cross builds: one ExternalProject per core, configured with
# cmake/arm-none-eabi.cmake and QSMF_HOST=OFF from this same source tree, built on every host
# build (BUILD_ALWAYS: the sub-build's own ninja decides what is stale), so `cmake --build` then
# `ctest` builds and runs the firmware without a manual step. tests/boards runs the images under
# qemu-system-arm. Without the cross toolchain nothing is added here and tests/boards adds a test
# that fails and names the packages (tools/setup.sh installs them): never a silent skip.
include(ExternalProject)

find_program(QSMF_ARM_GCC arm-none-eabi-gcc)
find_program(QSMF_ARM_NM arm-none-eabi-nm)
find_program(QSMF_ARM_OBJDUMP arm-none-eabi-objdump)
find_program(QSMF_ARM_SIZE arm-none-eabi-size)
find_program(QSMF_QEMU_ARM qemu-system-arm)

# core -> qemu machine; the policy each image runs is chosen in boards/firmware.cmake.
set(QSMF_FIRMWARE_MCUS cortex-m4f cortex-m3 cortex-m0 CACHE STRING "Cores the host build makes firmware for")
# tests/boards reads these (a sibling directory scope, hence INTERNAL cache entries).
set(QSMF_FIRMWARE_ROOT ${CMAKE_BINARY_DIR}/firmware CACHE INTERNAL "Where the firmware builds go")

# OFF in the clang preset: its stage runs no qemu test (the ci stage runs them all), so building
# the three images again there only cost time.
option(QSMF_FIRMWARE "Build the Cortex-M firmware images and their qemu tests" ON)

if(NOT QSMF_FIRMWARE)
  set(QSMF_FIRMWARE_AVAILABLE OFF CACHE INTERNAL "The cross toolchain is here")
  message(STATUS "qsmf: QSMF_FIRMWARE is OFF: no firmware images and no qemu tests in this build")
elseif(QSMF_ARM_GCC AND QSMF_ARM_NM AND QSMF_ARM_OBJDUMP AND QSMF_ARM_SIZE)
  set(QSMF_FIRMWARE_AVAILABLE ON CACHE INTERNAL "The cross toolchain is here")
  foreach(mcu IN LISTS QSMF_FIRMWARE_MCUS)
    ExternalProject_Add(qsmf_firmware_${mcu}
      SOURCE_DIR ${PROJECT_SOURCE_DIR}
      BINARY_DIR ${QSMF_FIRMWARE_ROOT}/${mcu}
      CMAKE_ARGS
        -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi.cmake
        -DQSMF_MCU=${mcu}
        -DQSMF_HOST=OFF
        -DQSMF_BUILD_TESTS=OFF
        -DCMAKE_BUILD_TYPE=Release
        -DQSMF_WERROR=${QSMF_WERROR}
        -DQSMF_CCACHE=${QSMF_CCACHE}
      BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> --target qsmf_firmware
      INSTALL_COMMAND ""
      BUILD_ALWAYS ON
      # The console pool runs one firmware build at a time next to the host's own jobs.
      USES_TERMINAL_CONFIGURE ON
      USES_TERMINAL_BUILD ON)
  endforeach()
else()
  set(QSMF_FIRMWARE_AVAILABLE OFF CACHE INTERNAL "The cross toolchain is here")
  message(WARNING "arm-none-eabi toolchain not found: the firmware is not built and the "
                  "boards.toolchain test will fail (run tools/setup.sh)")
endif()
