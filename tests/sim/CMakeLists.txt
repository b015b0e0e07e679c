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

add_test(NAME sim.cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:qsmf-sim>
         ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sim.cli PROPERTIES LABELS sim)

add_test(NAME sim.plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.sh $<TARGET_FILE:qsmf-sim>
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

# Hardware in the loop. Without a bus: the scenario's frames through qsmf-node --replay must give
# exactly the offline reference. On a real vcan0 (user-mode Linux on this kernel): the frames
# played at 5x the scenario rate, qsmf-node filtering live; every output must arrive and equal the
# offline reference sample for sample (qsmf-sim --check exits 1 otherwise).
add_test(NAME sim.hil_replay
  COMMAND $<TARGET_FILE:qsmf-sim> --hil-replay --check --quiet --scenario ultrasonic-0cm,ultrasonic-80cm,encoder,encoder-angle
          --out ${CMAKE_CURRENT_BINARY_DIR}/hil-replay)
set_tests_properties(sim.hil_replay PROPERTIES LABELS sim)
# Not in the sanitizer build: an ASan binary cannot start inside user-mode Linux ("Shadow memory
# range interleaves with an existing memory mapping": UML maps ld.so at 0x40000000), and this
# kernel needs UML for vcan0. The replay test above covers the same code under the sanitizers.
if(NOT QSMF_SANITIZED)
  qsmf_add_vcan_test(NAME sim.hil_vcan TIMEOUT 240 LABELS sim
    COMMAND $<TARGET_FILE:qsmf-sim> --hil --check --quiet --speed 5 --scenario ultrasonic-0cm,encoder
            --out ${CMAKE_CURRENT_BINARY_DIR}/hil-vcan)
endif()

add_executable(qsmf_sim_hil_tests test_hil.cpp)
target_link_libraries(qsmf_sim_hil_tests PRIVATE qsmf::sim_hil GTest::gtest_main qsmf::warnings)
target_compile_definitions(qsmf_sim_hil_tests PRIVATE QSMF_NODE="$<TARGET_FILE:qsmf-node>")
add_dependencies(qsmf_sim_hil_tests qsmf-node)
gtest_discover_tests(qsmf_sim_hil_tests PROPERTIES LABELS sim DISCOVERY_TIMEOUT 60)
add_subdirectory(tune)
