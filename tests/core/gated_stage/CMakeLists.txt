# tests/core/gated_stage: qsmf::GatedStage against make_golden.py's reference (Debian python3 +
# numpy/scipy; it writes golden/*.txt, both committed), and core.gated_stage.golden_reproducible
# proves the committed files are what the script makes.
add_executable(qsmf_gated_stage_tests test_gated_stage.cpp)
target_link_libraries(qsmf_gated_stage_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_gated_stage_tests PRIVATE
  QSMF_GATED_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(qsmf_gated_stage_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)

add_test(NAME core.gated_stage.golden_reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/make_golden.py
          -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/golden
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden_rerun -DEXT=txt
          -P ${PROJECT_SOURCE_DIR}/tests/check_golden_reproducible.cmake)
