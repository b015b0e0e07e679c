# tools: command-line programs and test-harness scripts.
add_subdirectory(qsmf-filter)
add_subdirectory(qsmf-tune)
add_subdirectory(qsmf-bench)
# The vcan0 harness is the x86-64 host's (user-mode Linux); a cross build has no use for it.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(vcan)
endif()
add_subdirectory(python)
