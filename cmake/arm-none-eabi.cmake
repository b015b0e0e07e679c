# Toolchain file for bare-metal Arm Cortex-M (Debian's gcc-arm-none-eabi, newlib, libstdc++).
# The CPU flags come from QSMF_MCU (cortex-m4f | cortex-m3 | cortex-m0), so one file serves every
# board; boards/firmware.cmake adds the firmware flags (no exceptions, sections, --gc-sections).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(QSMF_ARM_GCC arm-none-eabi-gcc)
if(NOT QSMF_ARM_GCC)
  message(FATAL_ERROR "arm-none-eabi-gcc not found: run tools/setup.sh (Debian packages "
                      "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib)")
endif()
get_filename_component(_qsmf_arm_bin ${QSMF_ARM_GCC} DIRECTORY)
set(CMAKE_C_COMPILER ${_qsmf_arm_bin}/arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER ${_qsmf_arm_bin}/arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER ${_qsmf_arm_bin}/arm-none-eabi-gcc)
set(CMAKE_OBJCOPY ${_qsmf_arm_bin}/arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE ${_qsmf_arm_bin}/arm-none-eabi-size CACHE FILEPATH "")

# A bare-metal compiler cannot link a test executable without a board's startup and linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(QSMF_MCU "cortex-m4f" CACHE STRING "Target core: cortex-m4f (hard float), cortex-m3, cortex-m0")
set_property(CACHE QSMF_MCU PROPERTY STRINGS cortex-m4f cortex-m3 cortex-m0)
if(QSMF_MCU STREQUAL "cortex-m4f")
  set(_qsmf_cpu "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
elseif(QSMF_MCU STREQUAL "cortex-m3")
  set(_qsmf_cpu "-mcpu=cortex-m3 -mfloat-abi=soft")
elseif(QSMF_MCU STREQUAL "cortex-m0")
  set(_qsmf_cpu "-mcpu=cortex-m0 -mfloat-abi=soft")
else()
  message(FATAL_ERROR "QSMF_MCU='${QSMF_MCU}' is not one of cortex-m4f, cortex-m3, cortex-m0")
endif()
# The _INIT variables reach the compiler checks too, so the multilib (thumb/v7e-m+fp/hard, ...)
# is the same for everything CMake compiles. -ffp-contract=off: GCC contracts a*b+c into vfma even
# in ISO C++ mode (only ISO C turns it off), which would break bit-exactness with the host.
set(CMAKE_C_FLAGS_INIT "${_qsmf_cpu} -mthumb -ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "${_qsmf_cpu} -mthumb -ffp-contract=off")
set(CMAKE_ASM_FLAGS_INIT "${_qsmf_cpu} -mthumb")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_qsmf_cpu} -mthumb")

# Release is -O2, the usual firmware setting, instead of CMake's -O3 (which it appends to any
# _INIT value, so the cache entry is set here, before the compiler modules would set it).
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags for Release firmware builds")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags for Release firmware builds")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
