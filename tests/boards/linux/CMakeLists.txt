# tests/boards/linux: qsmf-node's own logic (boards/linux/src): the config parser, the counters
# and the allocation-free per-frame path, offline; the same allocation check on vcan0 (label vcan).
add_executable(test_node_config test_node_config.cpp)
target_link_libraries(test_node_config PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_config PRIVATE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
gtest_discover_tests(test_node_config)

# docs/node-keys.md is what qsmf-node-keys writes from the parser's key table.
add_executable(qsmf-node-keys node_keys.cpp)
target_link_libraries(qsmf-node-keys PRIVATE qsmf::node_lib qsmf::warnings)
add_test(NAME boards.linux.node_keys_documented
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:qsmf-node-keys>
          -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/node-keys.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_output.cmake)

# sensor = dbc in the configuration, against the worked example's DBC.
add_executable(test_node_config_dbc test_node_config_dbc.cpp)
target_link_libraries(test_node_config_dbc PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_config_dbc PRIVATE
  QSMF_DIFFDRIVE_DIR="${PROJECT_SOURCE_DIR}/boards/linux/examples/diffdrive")
gtest_discover_tests(test_node_config_dbc)

# qsmf-node --replay on the worked example's log (sensor = dbc, both wheels of one message),
# checked against canmatrix's decoding, PROTOCOL.md's output layout and (21) as written.
add_test(NAME boards.linux.node_dbc_replay
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_node_dbc_replay.py
          --node $<TARGET_FILE:qsmf-node> --sim $<TARGET_FILE:qsmf-sim>
          --work ${CMAKE_CURRENT_BINARY_DIR}/node_dbc_replay)
set_tests_properties(boards.linux.node_dbc_replay PROPERTIES TIMEOUT 300)

# One counter table behind --stats, the summary and the status frames.
add_executable(test_node_counters test_node_counters.cpp)
target_link_libraries(test_node_counters PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
gtest_discover_tests(test_node_counters)

# F = auto: the live tuning reported, the fixed channel until the first switch, --write-config.
add_executable(test_node_auto test_node_auto.cpp)
target_link_libraries(test_node_auto PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_auto PRIVATE
  QSMF_DIFFDRIVE_DIR="${PROJECT_SOURCE_DIR}/boards/linux/examples/diffdrive")
gtest_discover_tests(test_node_auto)

add_executable(test_node_alloc test_node_alloc.cpp)
target_link_libraries(test_node_alloc PRIVATE qsmf::node_lib qsmf::hal_host GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_alloc PRIVATE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
gtest_discover_tests(test_node_alloc)

# On vcan0: the same allocation check through socketcan::Bus. The binary runs whole inside
# vcan-run (gtest_discover_tests would list it on the host).
add_executable(test_node_alloc_vcan test_node_alloc.cpp)
target_link_libraries(test_node_alloc_vcan PRIVATE qsmf::node_lib qsmf::hal_host qsmf::hal_linux
                      GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_node_alloc_vcan PRIVATE QSMF_ALLOC_LIVE
  QSMF_EXAMPLE_CONF="${PROJECT_SOURCE_DIR}/boards/linux/qsmf-node.example.conf")
qsmf_add_vcan_test(NAME vcan_node_alloc TIMEOUT 180 COMMAND $<TARGET_FILE:test_node_alloc_vcan>)

# ChannelSamples (what qsmf-tune decodes a channel's candump frames with) yields exactly what the
# node's hal::Channel filters.
add_executable(test_channel_samples test_channel_samples.cpp)
target_link_libraries(test_channel_samples PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
target_compile_definitions(test_channel_samples PRIVATE
  QSMF_DIFFDRIVE_DIR="${PROJECT_SOURCE_DIR}/boards/linux/examples/diffdrive")
gtest_discover_tests(test_channel_samples)

# qsmf-node as a service, without systemd: the sd_notify messages offline (a unix datagram
# socket as $NOTIFY_SOCKET), then the live node on vcan0: READY/WATCHDOG/STATUS/STOPPING, a
# SIGHUP reload mid-stream with a valid and an invalid config (every frame accounted for), and
# the node without any privilege (test_node_service.py).
add_executable(test_node_service_notify test_node_service_notify.cpp)
target_link_libraries(test_node_service_notify PRIVATE qsmf::node_lib GTest::gtest_main qsmf::warnings)
gtest_discover_tests(test_node_service_notify)
foreach(case notify reload unprivileged sandbox)
  qsmf_add_vcan_test(NAME vcan_node_service_${case} TIMEOUT 180
    COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_node_service.py ${case}
            --node $<TARGET_FILE:qsmf-node> --config ${CMAKE_CURRENT_SOURCE_DIR}/service/node_a.conf
            --config-b ${CMAKE_CURRENT_SOURCE_DIR}/service/node_b.conf
            --config-bad ${CMAKE_CURRENT_SOURCE_DIR}/service/node_bad.conf
            --unit ${PROJECT_SOURCE_DIR}/boards/linux/systemd/qsmf-node@.service.in
            --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/service-${case})
  if(TEST vcan_node_service_${case})  # qsmf_add_vcan_test adds none in a sanitized build
    set_tests_properties(vcan_node_service_${case} PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL:")
  endif()
endforeach()
# F = auto on vcan0: its live tuning in STATUS=, --stats and --write-config, as a replay computes.
qsmf_add_vcan_test(NAME vcan_node_service_auto TIMEOUT 180
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_node_service.py auto
          --node $<TARGET_FILE:qsmf-node> --config ${CMAKE_CURRENT_SOURCE_DIR}/service/node_auto.conf
          --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/service-auto)
if(TEST vcan_node_service_auto)
  set_tests_properties(vcan_node_service_auto PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
