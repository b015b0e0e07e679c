# Debian packages (issue 12), built by CPack from the install components of cmake/install.cmake:
#   cd build/ci && cpack -G DEB          (or: cmake --build build/ci --target package)
#   libqsmf-dev   headers, the static host libraries, qsmfConfig.cmake, qsmf.pc, qsmf-host.pc,
#                 the DBC and PROTOCOL.md
#   qsmf-tools    qsmf-node, qsmf-filter, qsmf-sim (+ every program qsmf_install_program adds),
#                 the sim's data, man pages, /etc/qsmf/qsmf-node.example.conf (a conffile) and
#                 the systemd template unit qsmf-node@.service
#   python3-qsmf  the Python module in /usr/lib/python3/dist-packages/qsmf (component
#                 python_deb, tools/python), where it is built (QSMF_PYTHON_MODULE: not in a
#                 cross build such as arm64, whose packages are the two above)
# The packages install under /usr whatever CMAKE_INSTALL_PREFIX says; /etc/qsmf and
# /lib/systemd/system follow from that (qsmf_install_system_file), and the programs find their
# data relative to themselves, so any configured build can make them.
# tests/package checks them: contents, lintian, systemd-analyze verify, the programs extracted.
if(NOT QSMF_INSTALL OR NOT QSMF_TOP_LEVEL)
  return()
endif()

set(QSMF_DEB_MAINTAINER "qsmf maintainers <qsmf@example.org>" CACHE STRING
    "Maintainer field of the Debian packages")
set(_deb_gen ${CMAKE_BINARY_DIR}/qsmf-package/debian)
find_program(QSMF_GZIP gzip)

set(_qsmf_debs dev:libqsmf-dev tools:qsmf-tools)
if(TARGET qsmf_python_module)
  list(APPEND _qsmf_debs python_deb:python3-qsmf)
endif()

# Per package: /usr/share/doc/<package>/copyright and changelog.gz (Debian policy 12.5, 12.7).
foreach(pair IN LISTS _qsmf_debs)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 comp)
  list(GET pair 1 QSMF_DEB_PACKAGE)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/changelog.in ${_deb_gen}/${comp}/changelog @ONLY)
  execute_process(COMMAND ${QSMF_GZIP} -9nf ${_deb_gen}/${comp}/changelog RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake/package.cmake: gzip ${_deb_gen}/${comp}/changelog failed")
  endif()
  # python_deb's files only when a component install names it (cpack does), as its module's.
  set(only_asked "")
  if(comp STREQUAL "python_deb")
    set(only_asked EXCLUDE_FROM_ALL)
  endif()
  install(FILES ${CMAKE_CURRENT_LIST_DIR}/debian/copyright ${_deb_gen}/${comp}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${QSMF_DEB_PACKAGE} COMPONENT ${comp}
          ${only_asked})
endforeach()

# Maintainer scripts and the conffile list of the tools package.
file(WRITE ${_deb_gen}/tools/conffiles "/etc/qsmf/qsmf-node.example.conf\n")
foreach(script postinst prerm postrm)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/tools.${script} ${_deb_gen}/tools/${script}
                 COPYONLY)
endforeach()
if(TARGET qsmf_python_module)
  foreach(script postinst prerm)
    configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/python.${script}
                   ${_deb_gen}/python_deb/${script} COPYONLY)
  endforeach()
endif()

set(CPACK_GENERATOR DEB)   # `cmake --build <dir> --target package` makes the .debs too
set(CPACK_PACKAGE_NAME qsmf)
set(CPACK_PACKAGE_VENDOR "the qsmf authors")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${QSMF_DEB_MAINTAINER})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/packages)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL dev tools)
if(TARGET qsmf_python_module)
  list(APPEND CPACK_COMPONENTS_ALL python_deb)
endif()
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER ${QSMF_DEB_MAINTAINER})
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Debian's architecture name for what was built (a cross build's, not the host's).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
endif()

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libqsmf-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION
"realtime quadratic sliding mode filter: C++20 headers and libraries
qsmf removes impulsive and high-frequency noise from sensor signals in real
time and gives a smoothed derivative. This package has the freestanding,
allocation-free filter core and CAN HAL (header-only, for host programs and
Cortex-M firmware alike), the static host libraries (candump logs, the
SocketCAN backend), CMake package files (find_package(qsmf)), pkg-config files
(qsmf, qsmf-host), the CAN database qsmf.dbc and the wire protocol document.")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS qsmf-tools)

set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME qsmf-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION electronics)
set(CPACK_DEBIAN_TOOLS_DESCRIPTION
"realtime quadratic sliding mode filter: SocketCAN node and tools
qsmf removes impulsive and high-frequency noise from sensor signals in real
time and gives a smoothed derivative. This package has qsmf-node, which filters
encoder and ultrasonic sensor frames read from a SocketCAN interface and
publishes the filtered frames (a systemd template unit qsmf-node@.service runs
it on one interface), qsmf-filter, which filters numbers from standard input,
and qsmf-sim, the simulator with the paper's scenarios.")
set(CPACK_DEBIAN_TOOLS_PACKAGE_CONTROL_EXTRA
    "${_deb_gen}/tools/conffiles;${_deb_gen}/tools/postinst;${_deb_gen}/tools/prerm;${_deb_gen}/tools/postrm")
# dpkg-shlibdeps works out libc6/libstdc++6 for the host's own architecture only (CPack adds
# them to the list below); a cross build (arm64) names what Debian 12's GCC 12 programs need.
# procps: the unit's ExecReload= runs its /bin/kill.
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "procps")
if(NOT CMAKE_CROSSCOMPILING)
  set(CPACK_DEBIAN_TOOLS_PACKAGE_SHLIBDEPS ON)
else()
  set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS
      "libc6 (>= 2.34), libgcc-s1 (>= 3.0), libstdc++6 (>= 12), procps")
endif()

if(TARGET qsmf_python_module)
  set(CPACK_DEBIAN_PYTHON_DEB_PACKAGE_NAME python3-qsmf)
  set(CPACK_DEBIAN_PYTHON_DEB_PACKAGE_SECTION python)
  set(CPACK_DEBIAN_PYTHON_DEB_DESCRIPTION
"realtime quadratic sliding mode filter: Python 3 module
qsmf removes impulsive and high-frequency noise from sensor signals in real
time and gives a smoothed derivative. This package has the Python module qsmf
for numpy arrays: the filter and its comparators computed by qsmf's C++ core
(the same results as qsmf-filter and the node), the tuner that chooses the
filter's parameters from a recording, and readers of candump logs and of
qsmf-node channels.")
  # The extension is built for one python3 (its file name says which). pybind11 takes numpy's
  # C API from the imported numpy at run time, not from numpy's headers at build time, so there
  # is no python3-numpy-abiN to depend on. dpkg-shlibdeps adds the C and C++ libraries.
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)$" _qsmf_py "${QSMF_PYTHON_VERSION}")
  math(EXPR _qsmf_py_next "${CMAKE_MATCH_2} + 1")
  set(CPACK_DEBIAN_PYTHON_DEB_PACKAGE_DEPENDS "python3 (>= ${QSMF_PYTHON_VERSION}), \
python3 (<< ${CMAKE_MATCH_1}.${_qsmf_py_next}), python3-numpy")
  set(CPACK_DEBIAN_PYTHON_DEB_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PYTHON_DEB_PACKAGE_CONTROL_EXTRA
      "${_deb_gen}/python_deb/postinst;${_deb_gen}/python_deb/prerm")
endif()

include(CPack)
