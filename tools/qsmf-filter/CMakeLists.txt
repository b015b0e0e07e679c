# tools/qsmf-filter: the command-line filter (host only; uses the hosted C++ library freely).
add_executable(qsmf-filter
  main.cpp
  options.cpp
  filter_runner.cpp
  number_text.cpp
  csv_line.cpp)
target_link_libraries(qsmf-filter PRIVATE qsmf::core qsmf::warnings)
install(TARGETS qsmf-filter RUNTIME DESTINATION bin)
