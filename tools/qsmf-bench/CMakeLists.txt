# tools/qsmf-bench: Google Benchmark timings of qsmf, its comparators and the channel bank (not a
# test: run it by hand in an optimized build; tests/tools has only smoke runs, label "bench").
# ratios.py prints the ratio tables of one run from its JSON output; callgrind_counts.sh counts
# the instructions per step with qsmf-count-steps.

# Instruction counts per step under callgrind: needs no Google Benchmark.
add_executable(qsmf-count-steps count_steps.cpp bench_signal.cpp)
target_link_libraries(qsmf-count-steps PRIVATE qsmf::core qsmf::warnings)
# valgrind 3.19 (Debian 12) cannot read clang 14's default DWARF 5 and gives up; DWARF 4 it reads.
target_compile_options(qsmf-count-steps PRIVATE -gdwarf-4)

if(QSMF_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)  # libbenchmark-dev (tools/setup.sh installs it)
else()
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(STATUS "qsmf: Google Benchmark not found, qsmf-bench is not built")
    return()
  endif()
endif()

add_executable(qsmf-bench bench_filters.cpp bench_bank.cpp bench_signal.cpp)
target_link_libraries(qsmf-bench PRIVATE qsmf::core qsmf::program qsmf::warnings
                      benchmark::benchmark)

# qsmf-bench-tune: qsmf::tune on 10^5 samples, and its scoring loop per sample and candidate.
add_executable(qsmf-bench-tune bench_tune.cpp bench_signal.cpp)
target_link_libraries(qsmf-bench-tune PRIVATE qsmf::tune qsmf::warnings benchmark::benchmark)

# The same rows built for the build machine's own CPU (-march=native: AVX2 or AVX-512 where it
# has them), for the bank's -march=native figures. Run it only on the machine that built it.
option(QSMF_BENCH_NATIVE "Also build qsmf-bench-native (-march=native)" ON)
if(QSMF_BENCH_NATIVE)
  add_executable(qsmf-bench-native bench_filters.cpp bench_bank.cpp bench_signal.cpp)
  target_compile_options(qsmf-bench-native PRIVATE -march=native)
  target_compile_definitions(qsmf-bench-native PRIVATE QSMF_BENCH_NATIVE)
  target_link_libraries(qsmf-bench-native PRIVATE qsmf::core qsmf::program qsmf::warnings
                        benchmark::benchmark)
endif()
