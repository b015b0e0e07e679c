# tools: command-line programs and test-harness scripts.
add_subdirectory(qsmf-filter)
add_subdirectory(qsmf-tune)
add_subdirectory(qsmf-bench)
add_subdirectory(vcan)
