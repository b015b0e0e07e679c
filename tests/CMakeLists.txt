# The arm64 Linux build (preset arm64, a cross build) has its own test list, run under
# qemu-user: tests/arm64.
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(arm64)
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)
# Reference numerics come from Debian's python3-numpy/scipy (not the pyenv python on PATH).
find_program(QSMF_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(boards)
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(integration)
add_subdirectory(fuzz)
add_subdirectory(reliability)
add_subdirectory(package)
