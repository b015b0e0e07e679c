# tests/integration: qsmf-node end to end on a real vcan0 (label vcan; on this kernel inside
# user-mode Linux through tools/vcan/vcan-run), and the harness itself. The node's own logic is
# tested in tests/boards/linux, the SocketCAN backend in tests/hal/linux.
set(QSMF_INTEGRATION_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${QSMF_INTEGRATION_WORK})

# Host-driven cases: test_vcan_node.py prepares inputs and checks results with Python on the
# host (canmatrix, the reference of (21)); it runs the bus half through vcan-run itself, so the
# test fails, never skips, when no vcan0 can be made.
# (QSMF_VCAN_TESTS is OFF in sanitized builds: see tools/vcan/vcan.cmake.)
if(QSMF_VCAN_TESTS)
foreach(case filter lost malformed recovery burst stage gated)
  set(timeout 150)
  if(case STREQUAL burst)
    set(timeout 300)
  endif()
  math(EXPR harness_timeout "${timeout} - 30")
  add_test(NAME vcan_node_${case}
    COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_vcan_node.py ${case}
            --node $<TARGET_FILE:qsmf-node> --dbc ${PROJECT_SOURCE_DIR}/hal/qsmf.dbc
            --config ${CMAKE_CURRENT_SOURCE_DIR}/node_test.conf --work ${QSMF_INTEGRATION_WORK}
            --vcan-run ${QSMF_VCAN_RUN} --launcher $<TARGET_FILE:qsmf-uml-launch>
            --timeout ${harness_timeout})
  set_tests_properties(vcan_node_${case} PROPERTIES LABELS vcan TIMEOUT ${timeout})
endforeach()
# sensor = dbc on vcan0: a CAN FD message in, a CAN FD DBC message out, and a classical one.
add_test(NAME vcan_node_dbc
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_vcan_node_dbc.py
          --node $<TARGET_FILE:qsmf-node> --work ${QSMF_INTEGRATION_WORK}
          --vcan-run ${QSMF_VCAN_RUN} --launcher $<TARGET_FILE:qsmf-uml-launch> --timeout 120)
set_tests_properties(vcan_node_dbc PROPERTIES LABELS vcan TIMEOUT 150)
endif()

# The harness itself: exit status relayed, environment and cwd carried in, timeout, loud failure,
# no process left behind (about 15 UML boots: 2-3 s each on an idle host, 20 s on a loaded one).
if(QSMF_VCAN_TESTS)
  add_test(NAME vcan_harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_vcan_harness.sh
                                     ${QSMF_VCAN_RUN} $<TARGET_FILE:qsmf-uml-launch>)
  set_tests_properties(vcan_harness PROPERTIES LABELS vcan TIMEOUT 420)
endif()
