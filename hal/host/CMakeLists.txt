# hal/host: the hosted parts of the HAL (qsmf::hal_host): the candump log reader and writer, the
# escaping of control bytes that every text reader's messages use (text_escape.hpp), the DBC
# reader and writer, the samples of a DBC signal in a log, qsmf's frames as DBC messages. They use
# the hosted C++ library (std::string, streams), so they stay out of the freestanding hal/include
# tree that firmware compiles.
add_library(qsmf_hal_host STATIC
  src/candump_log.cpp
  src/text_escape.cpp
  src/dbc.cpp
  src/dbc_log.cpp
  src/protocol_dbc.cpp
  src/number_text.cpp)
add_library(qsmf::hal_host ALIAS qsmf_hal_host)
target_include_directories(qsmf_hal_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_hal_host PUBLIC qsmf::hal PRIVATE qsmf::warnings)
target_compile_features(qsmf_hal_host PUBLIC cxx_std_20)
# Position-independent: the Python module (tools/python) links it into a shared object.
set_target_properties(qsmf_hal_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
qsmf_install_library(qsmf_hal_host HOST)

# qsmf::program: what every qsmf program says alike (--version with the git revision, the
# unknown-option and missing-value messages; program/program.hpp). Its own library, not part of
# qsmf::hal_host, so that a new revision relinks the programs only, not every test; not
# installed (a user's program has its own version; qsmf's number is qsmf/version.hpp).
add_library(qsmf_program STATIC program/program.cpp)
add_library(qsmf::program ALIAS qsmf_program)
target_include_directories(qsmf_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/program
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/program)
target_link_libraries(qsmf_program PRIVATE qsmf::core qsmf::hal_host qsmf::warnings)
target_compile_features(qsmf_program PUBLIC cxx_std_20)
# Position-independent: the Python module (qsmf.__version__) links it into a shared object.
set_target_properties(qsmf_program PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The revision is read at every build (a commit does not re-run CMake); the header is rewritten
# only when it changes (BYPRODUCTS: Ninja then rebuilds program.cpp only when it did).
find_package(Git QUIET)
set(_qsmf_git_header ${CMAKE_CURRENT_BINARY_DIR}/program/git_revision.hpp)
add_custom_target(qsmf_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT=${GIT_EXECUTABLE}
          -DOUT=${_qsmf_git_header} -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${_qsmf_git_header}
  COMMENT "git describe --always --dirty"
  VERBATIM)
add_dependencies(qsmf_program qsmf_git_revision)
