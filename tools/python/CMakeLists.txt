# tools/python: the qsmf Python package (issue 13): the compiled module _qsmf (pybind11, Debian's
# pybind11-dev) over the C++ core and the HAL, and the pure-Python layer qsmf/__init__.py.
#
# From the build tree, without installing:  PYTHONPATH=build/default/tools/python /usr/bin/python3
# Installed by cmake --install (component "python") into QSMF_PYTHON_INSTALL_DIR.
#
# Debian's interpreter /usr/bin/python3, with Debian's numpy: the python3 first on PATH may be
# another build (a pyenv one here has no numpy), and a module built for one interpreter does not
# load into another.
# A cross build (e.g. the arm64 preset) would find the build machine's Python headers: off there.
find_program(QSMF_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(QSMF_PYTHON AND NOT CMAKE_CROSSCOMPILING)
  set(Python3_EXECUTABLE ${QSMF_PYTHON})
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
endif()
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT CMAKE_CROSSCOMPILING)
  set(_qsmf_python_default ON)
else()
  set(_qsmf_python_default OFF)
endif()
option(QSMF_PYTHON_MODULE "Build the qsmf Python module (on when Debian's pybind11 is found)"
       ${_qsmf_python_default})
if(NOT QSMF_PYTHON_MODULE)
  message(STATUS "qsmf: the Python module is not built (QSMF_PYTHON_MODULE is OFF; "
                 "tools/setup.sh installs pybind11-dev)")
  return()
endif()
if(CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "qsmf: QSMF_PYTHON_MODULE is ON in a cross build; the module is built for "
                      "the build machine's /usr/bin/python3 only")
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "qsmf: QSMF_PYTHON_MODULE is ON but /usr/bin/python3 with its headers or "
                      "pybind11 was not found: run tools/setup.sh (python3-dev, pybind11-dev)")
endif()

# NO_EXTRAS: no link-time optimization or stripping; the loop over an array is one function
# template in one translation unit and needs neither.
pybind11_add_module(qsmf_python_module MODULE NO_EXTRAS
  src/module.cpp
  src/kinds.cpp
  src/samples.cpp
  src/make_filter.cpp
  src/bind_filters.cpp
  src/frames.cpp
  src/candump.cpp
  src/decode.cpp
  src/tune.cpp
  src/bench_loop.cpp)
set_target_properties(qsmf_python_module PROPERTIES
  OUTPUT_NAME _qsmf
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/qsmf)
target_link_libraries(qsmf_python_module PRIVATE qsmf::core qsmf::registry qsmf::hal_host qsmf::node_lib
                                                 qsmf::tune qsmf::program qsmf::warnings)

# The package in the build tree: the module beside a copy of the Python files (configure_file
# re-runs when they change).
set(QSMF_PYTHON_FILES qsmf/__init__.py)
foreach(f IN LISTS QSMF_PYTHON_FILES)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()
set(QSMF_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL
    "PYTHONPATH for the qsmf package in the build tree")

# Debian puts packages for /usr/bin/python3 in <prefix>/lib/python3.X/dist-packages (on sys.path
# for the prefixes /usr/local and /usr alike).
set(QSMF_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the qsmf package (relative to the install prefix)")
install(TARGETS qsmf_python_module LIBRARY DESTINATION ${QSMF_PYTHON_INSTALL_DIR}/qsmf
        COMPONENT python)
install(FILES ${QSMF_PYTHON_FILES} DESTINATION ${QSMF_PYTHON_INSTALL_DIR}/qsmf COMPONENT python)

# The Debian package python3-qsmf (cmake/package.cmake) puts the same files where Debian's
# policy puts a packaged module, <prefix>/lib/python3/dist-packages (the extension's file name
# names the interpreter it is built for). A component of its own that only cpack asks for
# (EXCLUDE_FROM_ALL): a plain cmake --install puts the package in one place only.
install(TARGETS qsmf_python_module
        LIBRARY DESTINATION lib/python3/dist-packages/qsmf COMPONENT python_deb EXCLUDE_FROM_ALL)
install(FILES ${QSMF_PYTHON_FILES} DESTINATION lib/python3/dist-packages/qsmf
        COMPONENT python_deb EXCLUDE_FROM_ALL)
# The interpreter the module is built for, for the package's Depends.
set(QSMF_PYTHON_VERSION "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}" CACHE INTERNAL
    "The python3 (major.minor) the module is built for")
