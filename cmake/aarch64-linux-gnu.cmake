# Toolchain file for 64-bit Arm Linux (a Raspberry Pi 4/5, a BeagleBone AI-64, ...): Debian's
# g++-aarch64-linux-gnu cross compiler and its libc in /usr/aarch64-linux-gnu. Where
# qemu-aarch64-static is installed (Debian's qemu-user-static) it is the emulator CMake runs the
# build's programs with (add_test, gtest_discover_tests, help2man), so `ctest` in an arm64 build
# runs the arm64 binaries on an x86-64 host. Preset: arm64 (CMakePresets.json).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

find_program(QSMF_AARCH64_GXX aarch64-linux-gnu-g++)
if(NOT QSMF_AARCH64_GXX)
  message(FATAL_ERROR "aarch64-linux-gnu-g++ not found: run tools/setup.sh (Debian package "
                      "g++-aarch64-linux-gnu)")
endif()
get_filename_component(_qsmf_a64_bin ${QSMF_AARCH64_GXX} DIRECTORY)
set(CMAKE_C_COMPILER ${_qsmf_a64_bin}/aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER ${_qsmf_a64_bin}/aarch64-linux-gnu-g++)

set(QSMF_AARCH64_SYSROOT /usr/aarch64-linux-gnu CACHE PATH "The target's libc (Debian's cross libc)")
set(CMAKE_FIND_ROOT_PATH ${QSMF_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

find_program(QSMF_QEMU_AARCH64 qemu-aarch64-static)
if(QSMF_QEMU_AARCH64)
  # -L: where the emulated program's dynamic loader and libraries are.
  set(CMAKE_CROSSCOMPILING_EMULATOR ${QSMF_QEMU_AARCH64} -L ${QSMF_AARCH64_SYSROOT})
endif()
