# tests/reliability (issue 6): bad-input tables (one table-driven gtest per boundary; each row
# states the expected error or counted rejection), and on vcan0 fault injection and soak.
add_executable(qsmf-reliability-tables
  bad_params_test.cpp
  bad_samples_test.cpp
  bad_frames_test.cpp
  bad_candump_test.cpp)
target_link_libraries(qsmf-reliability-tables PRIVATE qsmf::core qsmf::hal qsmf::hal_host qsmf::warnings
                      GTest::gtest_main)
gtest_discover_tests(qsmf-reliability-tables TEST_PREFIX "reliability." PROPERTIES LABELS "reliability")
