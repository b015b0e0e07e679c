# tools/qsmf-bench: Google Benchmark timings of qsmf and its comparators (not a test: run it by
# hand in an optimized build; tests/tools has only smoke runs, label "bench"). ratios.py prints
# the qsmf / Butterworth table of one run from its JSON output; callgrind_counts.sh counts the
# instructions per step with qsmf-count-steps.

# Instruction counts per step under callgrind: needs no Google Benchmark.
add_executable(qsmf-count-steps count_steps.cpp bench_signal.cpp)
target_link_libraries(qsmf-count-steps PRIVATE qsmf::core qsmf::warnings)
# valgrind 3.19 (Debian 12) cannot read clang 14's default DWARF 5 and gives up; DWARF 4 it reads.
target_compile_options(qsmf-count-steps PRIVATE -gdwarf-4)

if(QSMF_TOP_LEVEL)
  find_package(benchmark REQUIRED)  # libbenchmark-dev (tools/setup.sh installs it)
else()
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(STATUS "qsmf: Google Benchmark not found, qsmf-bench is not built")
    return()
  endif()
endif()

add_executable(qsmf-bench bench_filters.cpp bench_signal.cpp)
target_link_libraries(qsmf-bench PRIVATE qsmf::core qsmf::warnings benchmark::benchmark)

# qsmf-bench-tune: qsmf::tune on 10^5 samples, and its scoring loop per sample and candidate.
add_executable(qsmf-bench-tune bench_tune.cpp bench_signal.cpp)
target_link_libraries(qsmf-bench-tune PRIVATE qsmf::tune qsmf::warnings benchmark::benchmark)
