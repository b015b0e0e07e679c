# tests/tools/python: the qsmf Python module (tools/python), with Debian's pytest, one ctest per
# file (label "python"). The package is imported from the build tree, as the docs tell users to.
set(python_tests
  test_cli
  test_golden
  test_reference
  test_state
  test_errors
  test_threads
  test_leaks
  test_candump
  test_install)
set(python_env
  "PYTHONPATH=${QSMF_PYTHON_BUILD_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "QSMF_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "QSMF_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "QSMF_CMAKE=${CMAKE_COMMAND}"
  "QSMF_FILTER=$<TARGET_FILE:qsmf-filter>")
foreach(t IN LISTS python_tests)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
    continue()
  endif()
  add_test(NAME tools.python.${t}
    COMMAND ${QSMF_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
  set_tests_properties(tools.python.${t} PROPERTIES LABELS "python" TIMEOUT 600
    ENVIRONMENT "${python_env}")
endforeach()
