# tests/tools/python: the qsmf Python module (tools/python), with Debian's pytest, one ctest per
# file (label "python"). The package is imported from the build tree, as docs/python.md tells
# users to.
set(python_tests
  test_cli
  test_golden
  test_reference
  test_state
  test_errors
  test_threads
  test_leaks
  test_candump
  test_decode
  test_tune
  test_install
  test_frontends
  test_auto)
set(python_env
  "PYTHONPATH=${QSMF_PYTHON_BUILD_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "QSMF_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "QSMF_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "QSMF_CMAKE=${CMAKE_COMMAND}"
  "QSMF_FILTER=$<TARGET_FILE:qsmf-filter>"
  "QSMF_NODE=$<TARGET_FILE:qsmf-node>"
  "QSMF_TUNE=$<TARGET_FILE:qsmf-tune>"
  "QSMF_REGISTRY_LIST=$<TARGET_FILE:qsmf-registry-list>"
  "QSMF_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}")

# Under the asan preset the module is instrumented but /usr/bin/python3 is not: the sanitizer
# runtimes must be loaded first (LD_PRELOAD), leak detection at exit is off (the interpreter
# keeps its objects until the process ends, by design; test_leaks measures leaks instead), and
# for test_leaks ASan's quarantine is off, so that freed memory is reused and resident memory
# means what it means without ASan.
set(asan_options "")
if(QSMF_SANITIZED)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "qsmf: the Python tests under sanitizers preload GCC's libasan and "
                        "libubsan; set QSMF_PYTHON_MODULE=OFF for a sanitized build with "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(preload "")
  foreach(rt libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${rt}
                    OUTPUT_VARIABLE rt_path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${rt_path}" OR NOT EXISTS "${rt_path}")
      message(FATAL_ERROR "qsmf: ${CMAKE_CXX_COMPILER} has no ${rt} for the Python tests")
    endif()
    string(APPEND preload "${rt_path} ")
  endforeach()
  string(STRIP "${preload}" preload)
  list(APPEND python_env "LD_PRELOAD=${preload}"
              "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
  set(asan_options "halt_on_error=1:detect_leaks=0")
endif()

foreach(t IN LISTS python_tests)
  add_test(NAME tools.python.${t}
    COMMAND ${QSMF_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
  set(env ${python_env})
  if(asan_options)
    if(t STREQUAL "test_leaks")
      list(APPEND env "ASAN_OPTIONS=${asan_options}:quarantine_size_mb=0:thread_local_quarantine_size_kb=0")
    else()
      list(APPEND env "ASAN_OPTIONS=${asan_options}")
    endif()
  endif()
  set_tests_properties(tools.python.${t} PROPERTIES LABELS "python" TIMEOUT 900
    ENVIRONMENT "${env}")
endforeach()

# Instruction counts under callgrind, in the builds without sanitizers (valgrind cannot run
# ASan-instrumented code). clang builds carry DWARF 4 (top-level CMakeLists.txt), which
# valgrind 3.19 reads.
find_program(QSMF_VALGRIND valgrind)
if(NOT QSMF_SANITIZED AND QSMF_VALGRIND)
  add_test(NAME tools.python.test_instructions
    COMMAND ${QSMF_PYTHON} -m pytest -q -s -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_instructions.py)
  set_tests_properties(tools.python.test_instructions PROPERTIES LABELS "python;bench"
    TIMEOUT 900 ENVIRONMENT "${python_env}")
endif()
