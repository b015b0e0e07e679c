cmake_minimum_required(VERSION 3.25)
project(qsmf VERSION 0.1.0 LANGUAGES CXX C)

# qsmf: a realtime quadratic sliding mode filter (Jin, Kikuuwe, Yamamoto, algorithm (21)).
# Layers, each one target with a qsmf:: alias; arrows point downwards only:
#   core (freestanding, header-only) <- hal <- boards;  sim and tools use core and hal.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO mode, not gnu++20: GNU mode lets GCC contract a*b+c into an FMA, which would make the
# float filter's results depend on the target and break host/firmware bit-exactness.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(CMAKE_PROJECT_NAME STREQUAL PROJECT_NAME)
  set(QSMF_TOP_LEVEL ON)
else()
  set(QSMF_TOP_LEVEL OFF)
endif()

option(QSMF_BUILD_TESTS "Build the qsmf tests" ${QSMF_TOP_LEVEL})
option(QSMF_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(QSMF_HOST "Build the host parts (hal/linux, node, sim, tools); OFF for firmware-only builds" ON)

if(QSMF_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

include(cmake/warnings.cmake)

add_subdirectory(core)
add_subdirectory(hal)
# boards/ decides for itself: the node on the host, the firmware in a cross build (QSMF_HOST OFF).
add_subdirectory(boards)
if(QSMF_HOST)
  add_subdirectory(sim)
  add_subdirectory(tools)
endif()

if(QSMF_BUILD_TESTS AND QSMF_HOST)
  enable_testing()
  add_subdirectory(tests)
endif()
