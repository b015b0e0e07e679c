# tests/reliability (issue 6): bad-input tables (one table-driven gtest per boundary; each row
# states the expected error or counted rejection), and on vcan0 fault injection and soak.
add_executable(qsmf-reliability-tables
  test_bad_params.cpp
  test_bad_samples.cpp
  test_bad_frames.cpp
  test_bad_candump.cpp
  test_bad_text.cpp)
# test_bad_text.cpp drives every text reader: qsmf-filter's (filter_cli), qsmf-sim's (sim), the
# node's config (node_lib) and candump logs (hal_host).
target_link_libraries(qsmf-reliability-tables PRIVATE qsmf::core qsmf::hal qsmf::hal_host
                      qsmf::sim qsmf::filter_cli qsmf::node_lib qsmf::warnings GTest::gtest_main)
gtest_discover_tests(qsmf-reliability-tables TEST_PREFIX "reliability." PROPERTIES LABELS "reliability")

# Fault injection and soak on vcan0 (label vcan), through tools/vcan/vcan-run. The traffic and
# faults come from qsmf-fault-tool (raw SocketCAN, independent of the node's backend); the
# cases are in vcan_faults.sh, each checks the node's own counters against what was sent.
add_executable(qsmf-fault-tool tools/fault_tool.cpp)
target_link_libraries(qsmf-fault-tool PRIVATE qsmf::hal qsmf::warnings)  # hal: name tables only
set(QSMF_FAULTS_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(case downup delete errors flood sigstop stopdrain badconfig soak)
  qsmf_add_vcan_test(NAME vcan_fault_${case} TIMEOUT 180
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_faults.sh ${case} ${QSMF_FAULTS_WORK}/${case}
            $<TARGET_FILE:qsmf-node> $<TARGET_FILE:qsmf-fault-tool>
            ${CMAKE_CURRENT_SOURCE_DIR}/reliability_node.conf
    LABELS reliability)
endforeach()
