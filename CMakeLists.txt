cmake_minimum_required(VERSION 3.25)
project(qsmf VERSION 0.1.0 LANGUAGES CXX C)

# qsmf: a realtime quadratic sliding mode filter (Jin, Kikuuwe, Yamamoto, algorithm (21)).
# Layers, each one target with a qsmf:: alias; arrows point downwards only:
#   core (freestanding, header-only) <- hal <- boards;  sim and tools use core and hal.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO C++20 without GNU extensions. (This does not stop GCC from contracting a*b+c into an FMA in
# C++: qsmf::core asks for -ffp-contract=off itself, see core/CMakeLists.txt.)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# valgrind 3.19 (Debian 12) cannot read clang 14's default DWARF 5, and the callgrind checks need
# function names from every object a measured program links; -fdebug-default-version changes
# the format only, it does not turn on -g.
add_compile_options("$<$<COMPILE_LANG_AND_ID:CXX,Clang>:-fdebug-default-version=4>"
                    "$<$<COMPILE_LANG_AND_ID:C,Clang>:-fdebug-default-version=4>")

if(CMAKE_PROJECT_NAME STREQUAL PROJECT_NAME)
  set(QSMF_TOP_LEVEL ON)
else()
  set(QSMF_TOP_LEVEL OFF)
endif()

option(QSMF_BUILD_TESTS "Build the qsmf tests" ${QSMF_TOP_LEVEL})
option(QSMF_WERROR "Treat warnings as errors (CI turns this on)" OFF)
# A cross build (a user's firmware adding qsmf with add_subdirectory) gets only core and hal.
if(CMAKE_CROSSCOMPILING)
  set(_qsmf_host_default OFF)
else()
  set(_qsmf_host_default ON)
endif()
option(QSMF_HOST "Build the host parts (hal/linux, node, sim, tools); OFF for firmware-only builds"
       ${_qsmf_host_default})

if(QSMF_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

include(cmake/ccache.cmake)    # every compile through ccache when it is there
include(cmake/install.cmake)   # qsmf_install_library/program/data (every target's own CMakeLists)
include(cmake/warnings.cmake)

# As a subproject (add_subdirectory, FetchContent) qsmf builds only what the parent links.
set(_qsmf_all "")
if(NOT QSMF_TOP_LEVEL)
  set(_qsmf_all EXCLUDE_FROM_ALL)
endif()
add_subdirectory(core ${_qsmf_all})
if(EMSCRIPTEN)
  # The browser playground (preset wasm): the core, the registry, the tuner and the readers
  # compiled to WebAssembly, and the page; nothing of the node, the firmware or the tests.
  set(QSMF_HOST OFF)
  enable_testing()
  add_subdirectory(hal)
  add_subdirectory(tools/web)
  return()
endif()
add_subdirectory(hal ${_qsmf_all})
# boards/ decides for itself: the node on the host, the firmware in a cross build (QSMF_HOST OFF).
add_subdirectory(boards ${_qsmf_all})
if(QSMF_HOST)
  add_subdirectory(sim ${_qsmf_all})
  add_subdirectory(tools ${_qsmf_all})
endif()

if(QSMF_BUILD_TESTS AND QSMF_HOST)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/package.cmake)   # cpack -G DEB: the development and tools packages
