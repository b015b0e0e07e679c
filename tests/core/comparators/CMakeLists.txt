# tests/core/comparators: the comparison filters (EsdsEuler, Butterworth float and fixed, Median,
# OneEuro, KalmanCV) against independent references and their defining properties.
# make_golden.py (Debian python3 + numpy/scipy) writes golden/*.txt; both are committed, and
# core.comparators.golden_reproducible proves the committed files are what the script makes.
set(QSMF_COMPARATORS_GOLDEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/golden)

add_executable(qsmf_comparator_tests
  test_butterworth.cpp
  test_esds_euler.cpp
  test_median.cpp
  test_one_euro.cpp
  test_kalman_cv.cpp)
target_link_libraries(qsmf_comparator_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_comparator_tests PRIVATE
  QSMF_COMPARATORS_GOLDEN_DIR="${QSMF_COMPARATORS_GOLDEN_DIR}")
gtest_discover_tests(qsmf_comparator_tests TEST_PREFIX "core.comparators." DISCOVERY_TIMEOUT 60)

add_test(NAME core.comparators.golden_reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/make_golden.py
          -DCOMMITTED=${QSMF_COMPARATORS_GOLDEN_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden_rerun -DEXT=txt
          -P ${PROJECT_SOURCE_DIR}/tests/check_golden_reproducible.cmake)
