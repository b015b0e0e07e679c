# tests/hal: the freestanding HAL (frames, CRC, decoders, codecs, Channel), the candump log
# reader/writer against can-utils and python-can, and the DBC against python3-canmatrix.

find_program(QSMF_LOG2LONG log2long PATHS /usr/bin REQUIRED)
find_program(QSMF_LOG2ASC log2asc PATHS /usr/bin REQUIRED)

add_executable(qsmf_hal_tests
  test_crc8.cpp
  test_decode.cpp
  test_codecs.cpp
  test_channel.cpp
  test_candump_log.cpp
  test_text_escape.cpp
  test_tables.cpp)
target_link_libraries(qsmf_hal_tests PRIVATE qsmf::hal qsmf::hal_host qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_hal_tests PRIVATE
  QSMF_LOG2LONG="${QSMF_LOG2LONG}" QSMF_LOG2ASC="${QSMF_LOG2ASC}")
gtest_discover_tests(qsmf_hal_tests TEST_PREFIX "hal." DISCOVERY_TIMEOUT 30)

# Round trip against python-can's CanutilsLogReader/Writer, and log2long on what we write.
add_executable(qsmf_candump_rewrite candump_rewrite.cpp)
target_link_libraries(qsmf_candump_rewrite PRIVATE qsmf::hal_host qsmf::warnings)
add_test(NAME hal.candump_python_can_roundtrip
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_can_roundtrip.py
          $<TARGET_FILE:qsmf_candump_rewrite> ${QSMF_LOG2LONG})

# hal/qsmf.dbc read by python3-canmatrix decodes our frames to the values the C++ side computed.
add_executable(qsmf_dbc_frames dbc_frames.cpp)
target_link_libraries(qsmf_dbc_frames PRIVATE qsmf::hal qsmf::hal_host qsmf::warnings)
add_test(NAME hal.dbc_canmatrix
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_check.py
          $<TARGET_FILE:qsmf_dbc_frames> ${PROJECT_SOURCE_DIR}/hal/qsmf.dbc)

# The CRC choice (crc8.hpp, PROTOCOL.md): 0x2F has HD >= 4 over 96 bits, 0x1D does not.
add_test(NAME hal.crc_hamming_distance
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/crc_hamming_distance.py)

add_subdirectory(freestanding)
add_subdirectory(linux)

# Per-frame cost of Channel::on_frame in callgrind instruction counts (deterministic), with a
# generous bound so a regression that multiplies it fails. Skipped under sanitizers (their
# instrumentation is what would be counted).
add_executable(qsmf_channel_cost channel_cost.cpp)
target_link_libraries(qsmf_channel_cost PRIVATE qsmf::hal qsmf::warnings)
find_program(QSMF_VALGRIND valgrind)
if(QSMF_VALGRIND AND NOT QSMF_SANITIZED)
  add_test(NAME hal.channel_cost_callgrind
    COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/measure_channel_cost.py
            $<TARGET_FILE:qsmf_channel_cost> 5000 --max-per-frame 2000)
endif()

add_subdirectory(dbc)
