# tests/integration: qsmf-node and the SocketCAN backend on a real vcan0 (label vcan; on this
# kernel they run inside user-mode Linux through tools/vcan/vcan-run), and the node's unit tests.
set(QSMF_INTEGRATION_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${QSMF_INTEGRATION_WORK})

# Host-driven cases: vcan_node_test.py prepares inputs and checks results with Python on the
# host (canmatrix, the reference of (21)); it runs the bus half through vcan-run itself, so the
# test fails, never skips, when no vcan0 can be made.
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
