# tools/qsmf-tune: the tuner's command line (qsmf::tune). Reads standard input through qsmf-filter's
# own input lines (qsmf::filter_cli, over the shared recording reader in qsmf::sim), so both tools
# take and refuse exactly the same text, and a qsmf-node channel's frames from a candump log with
# the node's own configuration parser, decoder and codec (qsmf::node_lib, qsmf::hal_host).
add_library(qsmf_tune_cli STATIC tune_options.cpp tune_input.cpp tune_config.cpp)
target_include_directories(qsmf_tune_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qsmf_tune_cli PUBLIC qsmf::tune qsmf::filter_cli qsmf::node_lib qsmf::hal_host
                      PRIVATE qsmf::program qsmf::warnings)

add_executable(qsmf-tune main.cpp)
target_link_libraries(qsmf-tune PRIVATE qsmf_tune_cli qsmf::program qsmf::warnings)
qsmf_install_program(qsmf-tune NAME "pick qsmf's F and alpha from a noisy recording alone")
