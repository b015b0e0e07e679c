# tests/integration: qsmf-node and the SocketCAN backend on a real vcan0 (label vcan; on this
# kernel they run inside user-mode Linux through tools/vcan/vcan-run), and the node's unit tests.
set(QSMF_INTEGRATION_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${QSMF_INTEGRATION_WORK})

# Host-driven cases: vcan_node_test.py prepares inputs and checks results with Python on the
# host (canmatrix, the reference of (21)); it runs the bus half through vcan-run itself, so the
# test fails, never skips, when no vcan0 can be made.
# (QSMF_VCAN_TESTS is OFF in sanitized builds: see tools/vcan/vcan.cmake.)
if(QSMF_VCAN_TESTS)
foreach(case filter lost malformed recovery burst)
  set(timeout 150)
  if(case STREQUAL burst)
    set(timeout 300)
  endif()
  math(EXPR harness_timeout "${timeout} - 30")
  add_test(NAME vcan_node_${case}
    COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vcan_node_test.py ${case}
            --node $<TARGET_FILE:qsmf-node> --dbc ${PROJECT_SOURCE_DIR}/hal/qsmf.dbc
            --config ${CMAKE_CURRENT_SOURCE_DIR}/node_test.conf --work ${QSMF_INTEGRATION_WORK}
            --vcan-run ${QSMF_VCAN_RUN} --launcher $<TARGET_FILE:qsmf-uml-launch>
            --timeout ${harness_timeout})
  set_tests_properties(vcan_node_${case} PROPERTIES LABELS vcan TIMEOUT ${timeout})
endforeach()
endif()

# The node's config parser and its allocation-free per-frame path (no bus needed).
add_executable(test_node_config test_node_config.cpp)
target_link_libraries(test_node_config PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_config PRIVATE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
gtest_discover_tests(test_node_config)

add_executable(test_node_alloc test_node_alloc.cpp)
target_link_libraries(test_node_alloc PRIVATE qsmf::node_lib qsmf::hal_host GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_alloc PRIVATE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
gtest_discover_tests(test_node_alloc)

# On vcan0: the same allocation check through socketcan::Bus, and the backend's hygiene list.
# These binaries run whole inside vcan-run (gtest_discover_tests would list them on the host).
add_executable(test_node_alloc_vcan test_node_alloc.cpp)
target_link_libraries(test_node_alloc_vcan PRIVATE qsmf::node_lib qsmf::hal_host qsmf::hal_linux
                      GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_alloc_vcan PRIVATE QSMF_ALLOC_LIVE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
qsmf_add_vcan_test(NAME vcan_node_alloc TIMEOUT 180 COMMAND $<TARGET_FILE:test_node_alloc_vcan>)

add_executable(test_socketcan_vcan test_socketcan_vcan.cpp)
target_link_libraries(test_socketcan_vcan PRIVATE qsmf::hal_linux GTest::gtest_main qsmf::warnings)
qsmf_add_vcan_test(NAME vcan_socketcan_backend TIMEOUT 120 COMMAND $<TARGET_FILE:test_socketcan_vcan>)

# The harness itself: exit status relayed, environment and cwd carried in, timeout, loud failure.
if(QSMF_VCAN_TESTS)
  add_test(NAME vcan_harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_harness_test.sh
                                     ${QSMF_VCAN_RUN} $<TARGET_FILE:qsmf-uml-launch>)
  set_tests_properties(vcan_harness PROPERTIES LABELS vcan TIMEOUT 180)
endif()

# Bus::send under ENOBUFS/EAGAIN/EINTR on vcan0: the test interposes write() (and nanosleep, to
# record the pauses) in its own executable, since vcan never refuses a frame by itself.
add_executable(test_socketcan_enobufs test_socketcan_enobufs.cpp)
target_link_libraries(test_socketcan_enobufs PRIVATE qsmf::hal_linux GTest::gtest_main qsmf::warnings
                      ${CMAKE_DL_LIBS})
qsmf_add_vcan_test(NAME vcan_socketcan_enobufs TIMEOUT 120 COMMAND $<TARGET_FILE:test_socketcan_enobufs>)
