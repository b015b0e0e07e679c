# Cross build of the firmware images for QSMF_MCU (configured with cmake/arm-none-eabi.cmake,
# QSMF_HOST=OFF: the presets cortex-m4f / cortex-m3 / cortex-m0, or the host's superbuild).
#   qsmf-fw-<mcu>.elf      the scenario firmware (boards/common/firmware_main.cpp)
#   qsmf-fw-min-<mcu>.elf  the one-channel firmware, for flash/RAM figures
#   qsmf-fw-can-<mcu>.elf  the CAN-node firmware: raw frames through qsmf::hal::Channel
#                          (boards/common/can_node_main.cpp)
# Target `qsmf_firmware` builds them all (the superbuild builds only it).

# Board directory = qemu machine name.
if(QSMF_MCU STREQUAL "cortex-m4f")
  set(QSMF_BOARD mps2-an386)
  set(_fixed 0)
elseif(QSMF_MCU STREQUAL "cortex-m3")
  set(QSMF_BOARD mps2-an385)
  set(_fixed 1)
elseif(QSMF_MCU STREQUAL "cortex-m0")
  set(QSMF_BOARD microbit)
  set(_fixed 1)
else()
  message(FATAL_ERROR "boards/firmware.cmake: QSMF_MCU='${QSMF_MCU}' has no board")
endif()
set(_board_dir ${CMAKE_CURRENT_SOURCE_DIR}/${QSMF_BOARD})
set(_common ${CMAKE_CURRENT_SOURCE_DIR}/common)

# Any host python3 will do: the generator is pure Python.
find_program(QSMF_GEN_PYTHON NAMES python3 REQUIRED)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
include(${PROJECT_SOURCE_DIR}/cmake/generated_header.cmake)
qsmf_generated_header(${_gen}/scenarios.hpp ${_common}/gen_scenarios.py ${QSMF_GEN_PYTHON}
  "Generating the firmware's scenario tables")
add_custom_target(qsmf_fw_scenarios DEPENDS ${_gen}/scenarios.hpp)
qsmf_generated_header(${_gen}/can_frames.hpp ${_common}/gen_can_frames.py ${QSMF_GEN_PYTHON}
  "Generating the CAN-node firmware's frame tables")
add_custom_target(qsmf_fw_can_frames DEPENDS ${_gen}/can_frames.hpp)

# The flags a user's firmware builds the core with (README "Use it in your firmware").
add_library(qsmf_firmware_flags INTERFACE)
target_compile_options(qsmf_firmware_flags INTERFACE
  -ffunction-sections -fdata-sections
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>
  -fno-unwind-tables -fno-asynchronous-unwind-tables)
target_link_options(qsmf_firmware_flags INTERFACE
  -nostartfiles --specs=nano.specs -Wl,--gc-sections
  -L${_board_dir} -L${_common} -T${_board_dir}/memory.ld)

# The startup's .data copy and .bss fill stay loops: as memcpy/memset calls they would pull
# newlib's speed-optimised versions (about 460 bytes) into an image that needs neither.
set_source_files_properties(${_common}/startup.cpp PROPERTIES
  COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)

function(qsmf_add_firmware name source)
  add_executable(${name} ${source} ${_common}/startup.cpp)
  set_target_properties(${name} PROPERTIES SUFFIX .elf
    LINK_DEPENDS "${_board_dir}/memory.ld;${_common}/sections.ld")
  target_include_directories(${name} PRIVATE ${_board_dir} ${_common} ${_gen})
  target_compile_definitions(${name} PRIVATE QSMF_FW_FIXED=${_fixed})
  target_link_libraries(${name} PRIVATE qsmf::core qsmf::warnings qsmf_firmware_flags)
  target_link_options(${name} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  add_dependencies(${name} qsmf_fw_scenarios)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>)
endfunction()

qsmf_add_firmware(qsmf-fw-${QSMF_MCU} ${_common}/firmware_main.cpp)
qsmf_add_firmware(qsmf-fw-min-${QSMF_MCU} ${_common}/minimal_main.cpp)
qsmf_add_firmware(qsmf-fw-can-${QSMF_MCU} ${_common}/can_node_main.cpp)
target_link_libraries(qsmf-fw-can-${QSMF_MCU} PRIVATE qsmf::hal)
add_dependencies(qsmf-fw-can-${QSMF_MCU} qsmf_fw_can_frames)
set(_all qsmf-fw-${QSMF_MCU} qsmf-fw-min-${QSMF_MCU} qsmf-fw-can-${QSMF_MCU})
# Images that fault, hang and stay silent: the runner's own tests (tests/boards).
foreach(_bad IN ITEMS fault:1 hang:2 silent:3)
  string(REPLACE ":" ";" _bad ${_bad})
  list(GET _bad 0 _what)
  list(GET _bad 1 _code)
  qsmf_add_firmware(qsmf-fw-${_what}-${QSMF_MCU} ${_common}/misbehave_main.cpp)
  target_compile_definitions(qsmf-fw-${_what}-${QSMF_MCU} PRIVATE QSMF_MISBEHAVE=${_code})
  list(APPEND _all qsmf-fw-${_what}-${QSMF_MCU})
endforeach()
add_custom_target(qsmf_firmware ALL DEPENDS ${_all})

# `cmake --build --preset <mcu> --target qsmf_fw_run`: the scenario firmware under qemu, its
# files in <build>/run (the same run the host's ctest does, without the checks).
find_program(QSMF_QEMU_ARM qemu-system-arm)
if(QSMF_QEMU_ARM)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/run)
  add_custom_target(qsmf_fw_run
    COMMAND ${QSMF_QEMU_ARM} -M ${QSMF_BOARD} -nographic -monitor none -serial none
            -semihosting-config enable=on,target=native -icount shift=0
            -kernel $<TARGET_FILE:qsmf-fw-${QSMF_MCU}>
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/run
    DEPENDS qsmf-fw-${QSMF_MCU}
    USES_TERMINAL
    COMMENT "qemu-system-arm -M ${QSMF_BOARD}: qsmf-fw-${QSMF_MCU}.elf")
endif()
