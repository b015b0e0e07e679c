# tools/qsmf-filter: the command-line filter (host only; uses the hosted C++ library freely).
# Everything but main() is the library qsmf::filter_cli, so that other tools (the fuzz target)
# can link the option and sample parsers without listing these sources. The text of the input
# (numbers, CSV fields, control bytes) is read by the shared recording reader in qsmf::sim.
add_library(qsmf_filter_cli STATIC
  options.cpp
  filter_runner.cpp
  auto_tuning.cpp
  dbc_range_note.cpp
  input_lines.cpp)
add_library(qsmf::filter_cli ALIAS qsmf_filter_cli)
target_include_directories(qsmf_filter_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qsmf_filter_cli PUBLIC qsmf::core qsmf::registry qsmf::sim qsmf::hal_host
                      PRIVATE qsmf::tune qsmf::program qsmf::warnings)

add_executable(qsmf-filter main.cpp dbc_run.cpp)
target_link_libraries(qsmf-filter PRIVATE qsmf::filter_cli qsmf::program qsmf::warnings)
qsmf_install_program(qsmf-filter NAME "filter numbers from standard input with the quadratic sliding mode filter")
