# Runs PYTHON SCRIPT and fails unless its standard output equals the file EXPECTED byte for byte.
execute_process(COMMAND ${PYTHON} ${SCRIPT} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SCRIPT} failed (${rc})")
endif()
file(READ ${EXPECTED} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${EXPECTED} is not what ${SCRIPT} writes; regenerate it with: python3 ${SCRIPT} > ${EXPECTED}")
endif()
