# Fuzz targets for every parser of untrusted input (issue 6), one source file each.
#
# QSMF_FUZZ=ON (clang only; tools/fuzz/run-all.sh configures it): libFuzzer binaries
#   <build>/bin/qsmf-fuzz-<name> built with -fsanitize=fuzzer,address,undefined and no recovery.
#   Libraries they link should be built with -fsanitize=fuzzer-no-link,address,undefined in
#   CMAKE_CXX_FLAGS (run-all.sh passes it) so that coverage reaches into them.
# QSMF_FUZZ=OFF (the normal GCC build): the same targets are linked with replay_main.cpp and a
#   ctest fuzz_replay.<name> runs each over its committed seed corpus corpus/<name>/, so every
#   preset, the asan one included, replays the corpora and any crash input committed there.
option(QSMF_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

if(QSMF_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "QSMF_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                      "or use tools/fuzz/run-all.sh")
endif()

# One line per target, "name executable corpus-dir", for tools/fuzz/run-all.sh.
set(QSMF_FUZZ_LIST ${CMAKE_BINARY_DIR}/qsmf-fuzz-targets.txt)
file(WRITE ${QSMF_FUZZ_LIST} "")
add_custom_target(qsmf-fuzz-all)

function(qsmf_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  set(exe qsmf-fuzz-${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_executable(${exe} ${F_SOURCES})
  target_link_libraries(${exe} PRIVATE ${F_LIBS} qsmf::warnings)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(QSMF_FUZZ)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    target_sources(${exe} PRIVATE replay_main.cpp)
    add_test(NAME fuzz_replay.${name} COMMAND ${exe} ${corpus})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fuzz;reliability")
  endif()
  add_dependencies(qsmf-fuzz-all ${exe})
  file(APPEND ${QSMF_FUZZ_LIST} "${name} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${exe} ${corpus}\n")
endfunction()

qsmf_fuzz_target(filter SOURCES fuzz_filter.cpp LIBS qsmf::core)
qsmf_fuzz_target(decoders SOURCES fuzz_decoders.cpp LIBS qsmf::hal)
qsmf_fuzz_target(candump SOURCES fuzz_candump.cpp LIBS qsmf::hal_host)
qsmf_fuzz_target(dbc SOURCES fuzz_dbc.cpp LIBS qsmf::hal_host)
# qsmf-filter's parsers and runner (qsmf::filter_cli: everything but its main()).
qsmf_fuzz_target(cli SOURCES fuzz_cli.cpp LIBS qsmf::filter_cli)
qsmf_fuzz_target(config SOURCES fuzz_config.cpp LIBS qsmf::node_lib qsmf::hal_host)
# The shared recording reader (qsmf-filter, qsmf-sim, qsmf-tune) and qsmf-sim's CSV reader on it.
qsmf_fuzz_target(recording SOURCES fuzz_recording.cpp LIBS qsmf::sim)
