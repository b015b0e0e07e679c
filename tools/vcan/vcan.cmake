# qsmf_add_vcan_test(NAME <name> COMMAND <cmd> [<arg>...]
#                    [TIMEOUT <s>] [WORKING_DIRECTORY <dir>] [LABELS <l>...] [ENVIRONMENT <k=v>...])
# Adds a ctest that runs COMMAND through tools/vcan/vcan-run, i.e. with a live private vcan0 (on
# the host kernel if it can make one, else inside user-mode Linux). The test has the label "vcan"
# and fails (never skips) when no vcan0 can be made. vcan-run gets a timeout 15 s below ctest's,
# so a hung test is killed by the harness, which says so and kills UML, before ctest gives up.
# Generator expressions ($<TARGET_FILE:...>) are allowed in COMMAND.
set(QSMF_VCAN_RUN ${CMAKE_CURRENT_LIST_DIR}/vcan-run CACHE INTERNAL "the vcan0 harness script")

# Sanitized builds (the asan preset, QSMF_SANITIZED) register no vcan test: ASan's shadow memory
# (0x7fff8000 .. 0x10007fff8000) does not fit the address space of a process inside user-mode
# Linux (it ends at 0x7fc0000000), so an ASan binary aborts there at start-up ("Shadow memory
# range interleaves with an existing memory mapping"). The ci and clang presets run them all.
set(QSMF_VCAN_TESTS ON CACHE INTERNAL "")
if(QSMF_SANITIZED)
  set(QSMF_VCAN_TESTS OFF CACHE INTERNAL "")
  message(STATUS "qsmf: sanitized build: vcan tests are not registered (ASan cannot run inside user-mode Linux)")
endif()

function(qsmf_add_vcan_test)
  if(NOT QSMF_VCAN_TESTS)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;TIMEOUT;WORKING_DIRECTORY"
                        "COMMAND;LABELS;ENVIRONMENT")
  if(NOT arg_NAME OR NOT arg_COMMAND)
    message(FATAL_ERROR "qsmf_add_vcan_test: NAME and COMMAND are required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "qsmf_add_vcan_test(${arg_NAME}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 180)
  endif()
  if(arg_TIMEOUT LESS 30)
    message(FATAL_ERROR "qsmf_add_vcan_test(${arg_NAME}): TIMEOUT must be >= 30 s (UML boots in ~2-3 s, more under load)")
  endif()
  if(NOT arg_WORKING_DIRECTORY)
    set(arg_WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  math(EXPR harness_timeout "${arg_TIMEOUT} - 15")
  add_test(NAME ${arg_NAME}
           COMMAND ${QSMF_VCAN_RUN} --timeout ${harness_timeout}
                   --launcher $<TARGET_FILE:qsmf-uml-launch> -- ${arg_COMMAND}
           WORKING_DIRECTORY ${arg_WORKING_DIRECTORY})
  set_tests_properties(${arg_NAME} PROPERTIES LABELS "vcan;${arg_LABELS}" TIMEOUT ${arg_TIMEOUT})
  if(arg_ENVIRONMENT)
    set_tests_properties(${arg_NAME} PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT}")
  endif()
endfunction()
