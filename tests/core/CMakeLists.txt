# tests/core: the filter core against an independent reference and the paper's properties.
# reference/qsmf_reference.py (Debian python3 + numpy) writes golden/*.csv; both are committed and
# the test `core.golden_vectors_reproducible` proves the committed files are what the script makes.

set(QSMF_CORE_GOLDEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/golden)

add_executable(qsmf_core_tests
  test_golden.cpp
  test_properties.cpp
  test_bad_input.cpp
  test_constexpr.cpp
  test_setup_contract.cpp
  test_auto_filter.cpp
  test_auto_filter_derivative.cpp
  test_fixed_auto_filter.cpp
  test_isqrt.cpp
  test_fixed.cpp
  test_velocity_stage.cpp)
target_link_libraries(qsmf_core_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
target_compile_definitions(qsmf_core_tests PRIVATE QSMF_GOLDEN_DIR="${QSMF_CORE_GOLDEN_DIR}")
gtest_discover_tests(qsmf_core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)

# The channel bank against N Filters, bit for bit (test_bank.cpp). Built at the default x86-64 flags
# (SSE2) and again for each wider vector unit the build host can run, so that every vector width
# of the bank meets the scalar Filter at run time (the disassembly checks in freestanding/ cover
# the widths and targets this host cannot run).
add_executable(qsmf_bank_tests test_bank.cpp)
target_link_libraries(qsmf_bank_tests PRIVATE qsmf::core qsmf::warnings GTest::gtest_main)
gtest_discover_tests(qsmf_bank_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  foreach(_isa IN ITEMS avx2 avx512f)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"${_isa}\") ? 0 : 1; }"
      QSMF_HOST_RUNS_${_isa})
    if(QSMF_HOST_RUNS_${_isa})
      add_executable(qsmf_bank_tests_${_isa} test_bank.cpp)
      target_compile_options(qsmf_bank_tests_${_isa} PRIVATE -m${_isa})
      target_link_libraries(qsmf_bank_tests_${_isa} PRIVATE qsmf::core qsmf::warnings
        GTest::gtest_main)
      gtest_discover_tests(qsmf_bank_tests_${_isa} TEST_PREFIX "core.${_isa}." DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
endif()

# Rerun the reference into the build tree and require byte-identical files.
add_test(NAME core.golden_vectors_reproducible
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/reference/qsmf_reference.py
          -DCOMMITTED=${QSMF_CORE_GOLDEN_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden_rerun -DEXT=csv
          -P ${PROJECT_SOURCE_DIR}/tests/check_golden_reproducible.cmake)

add_subdirectory(freestanding)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/comparators/CMakeLists.txt)
  add_subdirectory(comparators)
endif()
add_subdirectory(gated_stage)
