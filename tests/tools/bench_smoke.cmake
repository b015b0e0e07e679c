# Runs qsmf-bench very briefly with JSON output, then ratios.py on that output; fails if either
# fails or a benchmark the ratio table needs is missing.
execute_process(COMMAND ${BENCH} --benchmark_min_time=0.001 --benchmark_out=${OUT} --benchmark_out_format=json
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "qsmf-bench failed (${rc})")
endif()
execute_process(COMMAND ${PYTHON} ${RATIOS} ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE table)
message("${table}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ratios.py failed (${rc})")
endif()
foreach(needed "qsmf/float/1ch" "butterworth/float/1ch" "qsmf/float/64ch" "qsmf/q16_16/1ch" "median21/float/1ch"
               "one_euro/float/1ch" "esds_be/float/1ch" "qsmf/float/1ch / butterworth/float/1ch: "
               "bank/float/64ch" "filters/float/64ch" "biquad_bank/float/64ch" "floor/float/64ch"
               "bank/double/1024ch" "bank/float/64ch / floor/float/64ch"
               "qsmf/float/1ch/saturating / latency floor" "latency_floor/double/1ch/quiet"
               "biquad/float/1ch/impulsive")
  string(FIND "${table}" "${needed}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "ratios.py output lacks '${needed}'")
  endif()
endforeach()
