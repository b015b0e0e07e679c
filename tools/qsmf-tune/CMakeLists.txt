# tools/qsmf-tune: the tuner's command line (qsmf::tune). Reads its input with qsmf-filter's own
# line, CSV and number readers (qsmf::filter_cli), so both tools accept exactly the same text.
add_library(qsmf_tune_cli STATIC tune_options.cpp tune_input.cpp)
target_include_directories(qsmf_tune_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qsmf_tune_cli PUBLIC qsmf::tune qsmf::filter_cli PRIVATE qsmf::warnings)

add_executable(qsmf-tune main.cpp)
target_link_libraries(qsmf-tune PRIVATE qsmf_tune_cli qsmf::warnings)
install(TARGETS qsmf-tune RUNTIME DESTINATION bin)
