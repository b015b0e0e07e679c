find_package(GTest REQUIRED)
include(GoogleTest)
# Reference numerics come from Debian's python3-numpy/scipy (not the pyenv python on PATH).
find_program(QSMF_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_subdirectory(core)
