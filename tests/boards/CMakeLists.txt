# tests/boards: the firmware images (built by boards/firmware_superbuild.cmake) run under
# qemu-system-arm -icount shift=0, then checked against the host. Every test has LABELS qemu.
#   boards.toolchain            fails, with the fix, if the cross toolchain or qemu is missing
#   boards.<mcu>.run            fixture: runs the scenario firmware, keeps its files in run/<mcu>
#   boards.<mcu>.run_minimal    fixture: runs the one-channel firmware
#   boards.runner_detects_*     the runner turns a fault, a hang and silence into failures
#   boards.Firmware.*           test_firmware.cpp: bit-exact outputs, budgets, sizes, symbols
#   boards.<mcu>.double_reference  check_double_reference.py: against (21) in double precision
#   boards.<mcu>.run_can        fixture: runs the CAN-node firmware (qsmf::hal::Channel on target)
#   boards.CanFirmware.*        test_can_firmware.cpp: output frames equal the host's Channels,
#                               counters equal the planted faults, instructions per frame, sizes

add_subdirectory(linux)  # qsmf-node's logic (host)
if(NOT QSMF_FIRMWARE)  # a preset that turns the firmware off on purpose (clang): no qemu tests
  return()
endif()
add_test(NAME boards.toolchain
  COMMAND ${CMAKE_COMMAND}
    "-DTOOLS=arm-none-eabi-gcc=${QSMF_ARM_GCC};arm-none-eabi-nm=${QSMF_ARM_NM};arm-none-eabi-objdump=${QSMF_ARM_OBJDUMP};arm-none-eabi-size=${QSMF_ARM_SIZE};qemu-system-arm=${QSMF_QEMU_ARM}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/require_tools.cmake)
set_tests_properties(boards.toolchain PROPERTIES LABELS qemu)

if(NOT QSMF_FIRMWARE_AVAILABLE)
  return()
endif()

set(_run_dir ${CMAKE_CURRENT_BINARY_DIR}/run)
set(_runner ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu.py)
set(_machine_cortex-m4f mps2-an386)
set(_machine_cortex-m3 mps2-an385)
set(_machine_cortex-m0 microbit)
foreach(mcu IN LISTS QSMF_FIRMWARE_MCUS)
  set(_bin ${QSMF_FIRMWARE_ROOT}/${mcu}/bin)
  set(_m ${_machine_${mcu}})
  add_test(NAME boards.${mcu}.run
    COMMAND ${QSMF_PYTHON} ${_runner} --qemu ${QSMF_QEMU_ARM} --machine ${_m}
      --elf ${_bin}/qsmf-fw-${mcu}.elf --workdir ${_run_dir}/${mcu} --expect QSMF-FW-DONE
      --timeout 120)
  add_test(NAME boards.${mcu}.run_minimal
    COMMAND ${QSMF_PYTHON} ${_runner} --qemu ${QSMF_QEMU_ARM} --machine ${_m}
      --elf ${_bin}/qsmf-fw-min-${mcu}.elf --workdir ${_run_dir}/${mcu}-min --expect QSMF-MIN
      --timeout 60)
  # Every run also sets up the fixture `qsmf_fw` that the gtest checks require (one name: a
  # list would not survive gtest_discover_tests' PROPERTIES).
  set_tests_properties(boards.${mcu}.run PROPERTIES
    FIXTURES_SETUP "qsmf_fw;qsmf_fw_${mcu}" LABELS qemu TIMEOUT 150)
  set_tests_properties(boards.${mcu}.run_minimal PROPERTIES
    FIXTURES_SETUP qsmf_fw LABELS qemu TIMEOUT 90)
endforeach()

# The runner's own failure detection, on images that misbehave on purpose (Cortex-M3).
foreach(_bad IN ITEMS fault hang silent)
  add_test(NAME boards.runner_detects_${_bad}
    COMMAND ${QSMF_PYTHON} ${_runner} --qemu ${QSMF_QEMU_ARM} --machine mps2-an385
      --elf ${QSMF_FIRMWARE_ROOT}/cortex-m3/bin/qsmf-fw-${_bad}-cortex-m3.elf
      --workdir ${_run_dir}/misbehave-${_bad} --expect QSMF-FW-DONE --timeout 5
      --expect-failure ${_bad})
  set_tests_properties(boards.runner_detects_${_bad} PROPERTIES LABELS qemu TIMEOUT 30)
endforeach()

foreach(_p IN ITEMS cortex-m4f:float cortex-m3:q16_16 cortex-m0:q16_16)
  string(REPLACE ":" ";" _p ${_p})
  list(GET _p 0 _mcu)
  list(GET _p 1 _policy)
  add_test(NAME boards.${_mcu}.double_reference
    COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_double_reference.py
      --gen ${PROJECT_SOURCE_DIR}/boards/common/gen_scenarios.py
      --out ${_run_dir}/${_mcu}/qsmf-out.bin --policy ${_policy})
  set_tests_properties(boards.${_mcu}.double_reference PROPERTIES
    FIXTURES_REQUIRED qsmf_fw_${_mcu} LABELS qemu)
endforeach()

# The host side of the comparison: the same generated scenarios, the same core.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
include(${PROJECT_SOURCE_DIR}/cmake/generated_header.cmake)
qsmf_generated_header(${_gen}/scenarios.hpp ${PROJECT_SOURCE_DIR}/boards/common/gen_scenarios.py
  ${QSMF_PYTHON} "Generating the scenario tables for the firmware tests")
add_executable(qsmf_boards_tests test_firmware.cpp ${_gen}/scenarios.hpp)
target_include_directories(qsmf_boards_tests PRIVATE ${_gen} ${PROJECT_SOURCE_DIR}/boards/common
  ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qsmf_boards_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_boards_tests PRIVATE
  QSMF_BOARDS_RUN_DIR="${_run_dir}" QSMF_FIRMWARE_ROOT="${QSMF_FIRMWARE_ROOT}"
  QSMF_ARM_NM="${QSMF_ARM_NM}" QSMF_ARM_OBJDUMP="${QSMF_ARM_OBJDUMP}"
  QSMF_ARM_SIZE="${QSMF_ARM_SIZE}")
# The images must exist before the tests read them.
foreach(mcu IN LISTS QSMF_FIRMWARE_MCUS)
  add_dependencies(qsmf_boards_tests qsmf_firmware_${mcu})
endforeach()
gtest_discover_tests(qsmf_boards_tests TEST_PREFIX "boards." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS qemu FIXTURES_REQUIRED qsmf_fw)

# The CAN-node firmware: raw frames (gen_can_frames.py) through qsmf::hal::Channel on the target,
# checked against the same Channel types compiled here.
foreach(mcu IN LISTS QSMF_FIRMWARE_MCUS)
  add_test(NAME boards.${mcu}.run_can
    COMMAND ${QSMF_PYTHON} ${_runner} --qemu ${QSMF_QEMU_ARM} --machine ${_machine_${mcu}}
      --elf ${QSMF_FIRMWARE_ROOT}/${mcu}/bin/qsmf-fw-can-${mcu}.elf --workdir ${_run_dir}/${mcu}-can
      --expect QSMF-CAN-DONE --timeout 60)
  set_tests_properties(boards.${mcu}.run_can PROPERTIES
    FIXTURES_SETUP qsmf_fw_can LABELS qemu TIMEOUT 90)
endforeach()
qsmf_generated_header(${_gen}/can_frames.hpp ${PROJECT_SOURCE_DIR}/boards/common/gen_can_frames.py
  ${QSMF_PYTHON} "Generating the CAN frame tables for the CAN firmware tests")
add_executable(qsmf_boards_can_tests test_can_firmware.cpp ${_gen}/can_frames.hpp)
target_include_directories(qsmf_boards_can_tests PRIVATE ${_gen} ${PROJECT_SOURCE_DIR}/boards/common
  ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qsmf_boards_can_tests PRIVATE qsmf::hal qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_boards_can_tests PRIVATE
  QSMF_BOARDS_RUN_DIR="${_run_dir}" QSMF_FIRMWARE_ROOT="${QSMF_FIRMWARE_ROOT}"
  QSMF_ARM_NM="${QSMF_ARM_NM}" QSMF_ARM_SIZE="${QSMF_ARM_SIZE}")
foreach(mcu IN LISTS QSMF_FIRMWARE_MCUS)
  add_dependencies(qsmf_boards_can_tests qsmf_firmware_${mcu})
endforeach()
gtest_discover_tests(qsmf_boards_can_tests TEST_PREFIX "boards." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS qemu FIXTURES_REQUIRED qsmf_fw_can)
