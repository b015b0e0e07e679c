# tests/sim: generators, metrics (against numpy), scenarios and the paper's results, the CLI, the
# plot script, and the per-sample instruction budgets under callgrind.
add_executable(qsmf_sim_tests test_generators.cpp test_metrics.cpp test_scenarios.cpp)
target_link_libraries(qsmf_sim_tests PRIVATE qsmf::sim qsmf::hal GTest::gtest_main qsmf::warnings)
target_compile_definitions(qsmf_sim_tests PRIVATE QSMF_SIM_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(qsmf_sim_tests PROPERTIES LABELS sim DISCOVERY_TIMEOUT 60)

# The golden files are what the committed Python references write: check they still agree.
add_test(NAME sim.golden_are_current
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_golden.cmake)
set_tests_properties(sim.golden_are_current PROPERTIES LABELS sim)

add_test(NAME sim.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:qsmf-sim>
         ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sim.cli PROPERTIES LABELS sim)

add_test(NAME sim.plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh $<TARGET_FILE:qsmf-sim>
         ${QSMF_PYTHON} ${PROJECT_SOURCE_DIR}/sim/plots/plot_traces.py ${CMAKE_CURRENT_BINARY_DIR}/plots)
set_tests_properties(sim.plots PROPERTIES LABELS sim)

# Deterministic per-sample budgets (instructions under callgrind). Not under the sanitizers:
# valgrind cannot run ASan binaries, and their instruction counts are not the product's.
if(NOT QSMF_SANITIZED)
  find_program(QSMF_VALGRIND valgrind REQUIRED)
  add_test(NAME sim.budget_callgrind
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/callgrind_budget.sh $<TARGET_FILE:qsmf-sim-steps>
            ${PROJECT_SOURCE_DIR}/sim/budgets.txt)
  set_tests_properties(sim.budget_callgrind PROPERTIES LABELS "sim;budget" TIMEOUT 600)
endif()
