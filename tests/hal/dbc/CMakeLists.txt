# tests/hal/dbc: the DBC reader (qsmf::hal_host) and the freestanding signal decoding/encoding
# (qsmf::hal) against python3-canmatrix, and their unit tests.

# The DBC files the comparison reads: hand-written ones in the style of real vehicle and robot
# files, one generated with every layout (make_layouts_dbc.py, reproduced byte for byte below).
set(QSMF_DBC_TEST_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/vehicle.dbc
  ${CMAKE_CURRENT_SOURCE_DIR}/robot.dbc
  ${CMAKE_CURRENT_SOURCE_DIR}/generated/layouts.dbc)

add_executable(qsmf_dbc_decode dbc_decode.cpp)
target_link_libraries(qsmf_dbc_decode PRIVATE qsmf::hal_host qsmf::warnings)
add_test(NAME hal.dbc.reader_vs_canmatrix
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_dbc_canmatrix.py
          $<TARGET_FILE:qsmf_dbc_decode> ${QSMF_DBC_TEST_FILES})

add_test(NAME hal.dbc.layouts_reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/make_layouts_dbc.py
          -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/generated -DOUT=${CMAKE_CURRENT_BINARY_DIR}/layouts
          -DEXT=dbc -P ${PROJECT_SOURCE_DIR}/tests/check_golden_reproducible.cmake)

# radar/: a DBC whose declared range is too tight for its signal, and a log of it
# (make_radar_log.py), for the range override of the decoder and the three front ends.
add_test(NAME hal.dbc.radar_log_reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/make_radar_log.py
          -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/radar -DOUT=${CMAKE_CURRENT_BINARY_DIR}/radar
          -DEXT=log -P ${PROJECT_SOURCE_DIR}/tests/check_golden_reproducible.cmake)

add_executable(qsmf_dbc_tests test_dbc_signal.cpp test_dbc_parse.cpp test_dbc_channel.cpp
  test_dbc_log.cpp)
target_link_libraries(qsmf_dbc_tests PRIVATE qsmf::hal qsmf::hal_host qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_dbc_tests PRIVATE QSMF_DBC_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  QSMF_PROTOCOL_DBC="${PROJECT_SOURCE_DIR}/hal/qsmf.dbc")
gtest_discover_tests(qsmf_dbc_tests TEST_PREFIX "hal.dbc." DISCOVERY_TIMEOUT 30)
