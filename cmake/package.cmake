# Debian packages (issue 12), built by CPack from the install components of cmake/install.cmake:
#   cd build/ci && cpack -G DEB          (or: cmake --build build/ci --target package)
#   libqsmf-dev   headers, the static host libraries, qsmfConfig.cmake, qsmf.pc, qsmf-host.pc,
#                 the DBC and PROTOCOL.md
#   qsmf-tools    qsmf-node, qsmf-filter, qsmf-sim (+ every program qsmf_install_program adds),
#                 the sim's data, man pages, /etc/qsmf/qsmf-node.example.conf (a conffile) and
#                 the systemd template unit qsmf-node@.service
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

# Per package: /usr/share/doc/<package>/copyright and changelog.gz (Debian policy 12.5, 12.7).
foreach(pair IN ITEMS dev:libqsmf-dev tools:qsmf-tools)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 comp)
  list(GET pair 1 QSMF_DEB_PACKAGE)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/changelog.in ${_deb_gen}/${comp}/changelog @ONLY)
  execute_process(COMMAND ${QSMF_GZIP} -9nf ${_deb_gen}/${comp}/changelog RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake/package.cmake: gzip ${_deb_gen}/${comp}/changelog failed")
  endif()
  install(FILES ${CMAKE_CURRENT_LIST_DIR}/debian/copyright ${_deb_gen}/${comp}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${QSMF_DEB_PACKAGE} COMPONENT ${comp})
endforeach()

# Maintainer scripts and the conffile list of the tools package.
file(WRITE ${_deb_gen}/tools/conffiles "/etc/qsmf/qsmf-node.example.conf\n")
foreach(script postinst prerm postrm)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/tools.${script} ${_deb_gen}/tools/${script}
                 COPYONLY)
endforeach()

set(CPACK_GENERATOR DEB)   # `cmake --build <dir> --target package` makes the .debs too
set(CPACK_PACKAGE_NAME qsmf)
set(CPACK_PACKAGE_VENDOR "the qsmf authors")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${QSMF_DEB_MAINTAINER})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/packages)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL dev tools)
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

include(CPack)
