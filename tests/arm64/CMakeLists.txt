# tests/arm64 (issue 12, label arm64): the tests of the arm64 Linux build (preset arm64,
# cmake/aarch64-linux-gnu.cmake), in place of the tests/ tree when cross-compiling. Every binary
# runs under qemu-aarch64-static (CMAKE_CROSSCOMPILING_EMULATOR; scripts get a wrapper that runs
# the program there):
#   arm64.core.*            tests/core/test_*.cpp: golden vectors of the Python reference of (21),
#                           the paper's properties, fixed point, isqrt
#   arm64.hal.*             tests/hal/test_*.cpp: CRC, decoders, codecs, Channel, candump logs
#   arm64.node.*            tests/boards/linux: the node's config parser and allocation-free path
#   arm64.qsmf_filter.*     tests/tools/test_qsmf_filter.py (independent references) on the arm64
#                           qsmf-filter
#   arm64.sim.hil_replay    the arm64 qsmf-sim drives the arm64 qsmf-node --replay: every output
#                           equals the offline reference
#   arm64.same_as_x86.*     qsmf-node --replay (three configs, float/double/fixed channels,
#                           malformed frames) and qsmf-filter give byte-identical output to the
#                           x86-64 build in QSMF_X86_BUILD (tools/test.sh builds it first)
# The live node on vcan0 under qemu-user: see docs/install.md (qemu-user cannot configure AF_CAN
# sockets, so there is no live arm64 test).
if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
  add_test(NAME arm64.emulator COMMAND ${CMAKE_COMMAND} -E echo
           "FAIL: qemu-aarch64-static not found (tools/setup.sh installs qemu-user-static)")
  set_tests_properties(arm64.emulator PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL:" LABELS arm64)
  return()
endif()
set_property(DIRECTORY PROPERTY LABELS arm64)
set(QSMF_X86_BUILD "" CACHE PATH "The x86-64 build the arm64 outputs are compared with (build/ci)")
find_program(QSMF_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(_tests ${PROJECT_SOURCE_DIR}/tests)

# GoogleTest built for arm64 from Debian's sources (libgtest-dev ships them in /usr/src).
set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
add_subdirectory(/usr/src/googletest ${CMAKE_CURRENT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
if(NOT TARGET GTest::gtest_main)  # googletest 1.12 names it itself
  add_library(GTest::gtest_main ALIAS gtest_main)
endif()
include(GoogleTest)

# A program's wrapper: scripts exec it, and it runs it under the emulator.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _emu)
function(qsmf_arm64_wrapper target out_var)
  set(w ${CMAKE_CURRENT_BINARY_DIR}/emulated/${target})
  file(GENERATE OUTPUT ${w} CONTENT "#!/bin/sh\nexec ${_emu} $<TARGET_FILE:${target}> \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
  set(${out_var} ${w} PARENT_SCOPE)
endfunction()

file(GLOB _core CONFIGURE_DEPENDS ${_tests}/core/test_*.cpp)
add_executable(arm64_core_tests ${_core})
target_link_libraries(arm64_core_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
target_include_directories(arm64_core_tests PRIVATE ${_tests}/core)
target_compile_definitions(arm64_core_tests PRIVATE QSMF_GOLDEN_DIR="${_tests}/core/golden")
gtest_discover_tests(arm64_core_tests TEST_PREFIX "arm64.core." DISCOVERY_TIMEOUT 120)

find_program(QSMF_LOG2LONG log2long PATHS /usr/bin REQUIRED)
find_program(QSMF_LOG2ASC log2asc PATHS /usr/bin REQUIRED)
file(GLOB _hal CONFIGURE_DEPENDS ${_tests}/hal/test_*.cpp)
add_executable(arm64_hal_tests ${_hal})
target_link_libraries(arm64_hal_tests PRIVATE qsmf::hal qsmf::hal_host qsmf::warnings GTest::gtest_main)
target_include_directories(arm64_hal_tests PRIVATE ${_tests}/hal)
target_compile_definitions(arm64_hal_tests PRIVATE
  QSMF_LOG2LONG="${QSMF_LOG2LONG}" QSMF_LOG2ASC="${QSMF_LOG2ASC}")
gtest_discover_tests(arm64_hal_tests TEST_PREFIX "arm64.hal." DISCOVERY_TIMEOUT 120)

foreach(t config alloc counters)
  add_executable(arm64_node_${t} ${_tests}/boards/linux/test_node_${t}.cpp)
  target_link_libraries(arm64_node_${t} PRIVATE qsmf::node_lib qsmf::hal_host GTest::gtest_main
                        qsmf::warnings)
  target_compile_definitions(arm64_node_${t} PRIVATE
    QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
  gtest_discover_tests(arm64_node_${t} TEST_PREFIX "arm64.node." DISCOVERY_TIMEOUT 120)
endforeach()

# qsmf-filter against tests/tools' independent references, one test per test class there.
qsmf_arm64_wrapper(qsmf-filter _filter)
# The gated stage's direct reference (tests/tools/gated_stage_step.cpp) on the arm64 too.
add_executable(arm64_gated_stage_step ${_tests}/tools/gated_stage_step.cpp)
target_link_libraries(arm64_gated_stage_step PRIVATE qsmf::core qsmf::warnings)
qsmf_arm64_wrapper(arm64_gated_stage_step _gated_step)
file(STRINGS ${_tests}/tools/test_qsmf_filter.py _classes REGEX "^class [A-Za-z]+Test\\(")
list(TRANSFORM _classes REPLACE "^class ([A-Za-z]+Test)\\(.*" "\\1")
if(NOT _classes)
  message(FATAL_ERROR "tests/arm64: no test class found in tests/tools/test_qsmf_filter.py")
endif()
foreach(group IN LISTS _classes)
  add_test(NAME arm64.qsmf_filter.${group}
    COMMAND ${QSMF_PYTHON} ${_tests}/tools/test_qsmf_filter.py --binary ${_filter}
            --example ${PROJECT_SOURCE_DIR}/tools/qsmf-filter/example.txt
            --gated-stage-step ${_gated_step} ${group})
  set_tests_properties(arm64.qsmf_filter.${group} PROPERTIES TIMEOUT 600)
endforeach()

qsmf_arm64_wrapper(qsmf-node _node)
qsmf_arm64_wrapper(qsmf-sim _sim)
add_test(NAME arm64.sim.hil_replay
  COMMAND ${_sim} --hil-replay --check --quiet --node ${_node}
          --scenario ultrasonic-0cm,ultrasonic-80cm,encoder,encoder-angle
          --out ${CMAKE_CURRENT_BINARY_DIR}/hil-replay)
set_tests_properties(arm64.sim.hil_replay PROPERTIES TIMEOUT 300)

foreach(what node filter)
  add_test(NAME arm64.same_as_x86.${what}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/same_as_x86.sh ${what} "${QSMF_X86_BUILD}"
            ${CMAKE_CURRENT_BINARY_DIR}/emulated ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/same_as_x86/${what})
  set_tests_properties(arm64.same_as_x86.${what} PROPERTIES TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "FAIL:")
endforeach()

# Not a test: what qemu-user passes through of SocketCAN (see can_probe.cpp, docs/install.md).
add_executable(qsmf-can-probe can_probe.cpp)
target_link_libraries(qsmf-can-probe PRIVATE qsmf::warnings)
qsmf_arm64_wrapper(qsmf-can-probe _probe)
