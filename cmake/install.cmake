# Install and export rules (issue 12). The CMakeLists.txt that owns a target adds it to the
# package in one line:
#   qsmf_install_library(<target> [HOST] [DEPENDS <package>...] [GENERATED_INCLUDE <dir>])
#       a library exported as qsmf::<name> (the target's name less "qsmf_"), with the headers
#       of its include/ directory and of GENERATED_INCLUDE (headers CMake writes in the build
#       tree, e.g. qsmf/version.hpp). Without HOST it must be freestanding (core, hal: a firmware
#       build can use it); HOST libraries (hosted C++, Linux) go to the host export set, which a
#       consumer gets only when it builds for the system and processor they were built for.
#       DEPENDS names packages the library's link interface needs (find_dependency in the
#       installed qsmfConfig.cmake), e.g. DEPENDS Threads.
#   qsmf_install_program(<target> NAME "<one line for the man page>" [INCLUDE <file.h2m>])
#       a program in bin/ (the tools package), with a man page made from its --help by help2man.
#   qsmf_install_data(<file-or-dir>... DESTINATION <dir under share/qsmf> [COMPONENT <c>])
#       data a program finds relative to its own directory (bin/../share/qsmf/...).
# Components: "dev" (headers, libraries, CMake and pkg-config files, the DBC and protocol
# document) and "tools" (programs, their data and man pages, /etc/qsmf, the systemd unit);
# cmake/package.cmake turns them into the Debian packages.
#
# The package files are written at the end of the top-level directory (cmake_language DEFER),
# once every subdirectory has added its targets:
#   <datadir>/cmake/qsmf/qsmfConfig.cmake, qsmfConfigVersion.cmake (SameMajorVersion,
#       architecture-independent: core and hal are header-only, so a Cortex-M build with
#       4-byte pointers can use the same package), qsmf-targets.cmake, qsmf-host-targets.cmake;
#   <datadir>/pkgconfig/qsmf.pc (core + hal) and <libdir>/pkgconfig/qsmf-host.pc (+ the host
#       libraries); both find their prefix relative to themselves (${pcfiledir}), so a staged or
#       relocated install works.
# The CMake files go under share/ (not lib/<multiarch>/): a cross build for arm-none-eabi has no
# library architecture and searches only <prefix>/lib/cmake and <prefix>/share/cmake.
# Libraries go to lib/<multiarch> wherever the compiler has a library architecture (Debian and
# Ubuntu, cross builds included), not only for the prefix /usr as GNUInstallDirs would: the
# packages are made from any configured build, and qsmf-host.pc belongs where pkg-config looks
# for the target's libraries.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH "Object code libraries (LIBDIR)")
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(QSMF_INSTALL "Add qsmf's install rules (off by default when qsmf is a subproject)"
       ${QSMF_TOP_LEVEL})

set(QSMF_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/qsmf)
set(QSMF_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/qsmf)
# Installed directories are world-readable whatever the umask of whoever installs.
set(CMAKE_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
    GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

find_program(QSMF_HELP2MAN help2man)
find_program(QSMF_GZIP gzip)

function(qsmf_install_library target)
  if(NOT QSMF_INSTALL)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 arg "HOST" "GENERATED_INCLUDE" "DEPENDS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "qsmf_install_library(${target}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  string(REGEX REPLACE "^qsmf_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(arg_HOST)
    set(export qsmf-host-targets)
    set_property(GLOBAL APPEND PROPERTY QSMF_INSTALLED_HOST_LIBS ${target})
  else()
    set(export qsmf-targets)
  endif()
  install(TARGETS ${target} EXPORT ${export}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  get_target_property(src ${target} SOURCE_DIR)
  if(EXISTS ${src}/include)
    install(DIRECTORY ${src}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
    set_property(GLOBAL APPEND PROPERTY QSMF_INSTALLED_HEADER_DIRS ${src}/include)
  endif()
  if(arg_GENERATED_INCLUDE)
    install(DIRECTORY ${arg_GENERATED_INCLUDE}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            COMPONENT dev)
    set_property(GLOBAL APPEND PROPERTY QSMF_INSTALLED_HEADER_DIRS ${arg_GENERATED_INCLUDE})
  endif()
  set_property(GLOBAL APPEND PROPERTY QSMF_INSTALLED_DEPENDENCIES ${arg_DEPENDS})
endfunction()

function(qsmf_install_program target)
  if(NOT QSMF_INSTALL)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "NAME;INCLUDE" "")
  if(NOT arg_NAME)
    message(FATAL_ERROR "qsmf_install_program(${target}): NAME \"<what it does>\" is required (the man page's NAME line)")
  endif()
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  set_property(GLOBAL APPEND PROPERTY QSMF_INSTALLED_PROGRAMS ${target})
  # The man page: help2man runs the program's --help (a cross build runs it under
  # CMAKE_CROSSCOMPILING_EMULATOR, or makes no man page without one).
  if(CMAKE_CROSSCOMPILING AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
    return()
  endif()
  if(NOT QSMF_HELP2MAN OR NOT QSMF_GZIP)
    message(WARNING "qsmf: help2man or gzip not found: no man page for ${target} (tools/setup.sh installs help2man)")
    return()
  endif()
  set(dir ${CMAKE_BINARY_DIR}/man/man1)
  set(page ${dir}/${target}.1)
  set(include_args "")
  set(include_dep "")
  if(arg_INCLUDE)
    get_filename_component(inc ${arg_INCLUDE} ABSOLUTE)
    set(include_args --include=${inc})
    set(include_dep ${inc})
  endif()
  # The program itself as help2man's target: with an emulator, a wrapper of the same name that
  # runs it there (help2man takes the program's name from the file it runs).
  set(prog $<TARGET_FILE:${target}>)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emu)
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/man/emulated/${target}
         CONTENT "#!/bin/sh\nexec ${emu} $<TARGET_FILE:${target}> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                          WORLD_READ WORLD_EXECUTE)
    set(prog ${CMAKE_BINARY_DIR}/man/emulated/${target})
  endif()
  # SOURCE_DATE_EPOCH: the page carries a fixed date, not the build's (reproducible pages);
  # gzip -9n as Debian wants man pages (no name, no time stamp in the header). The version is
  # the first line of the program's --version ("<program> (qsmf) <version>": the page's footer
  # reads "qsmf <version>"); help2man running --version itself would copy its git revision line
  # into the page, which would then differ from commit to commit.
  add_custom_command(
    OUTPUT ${page}.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=1735689600
            ${QSMF_HELP2MAN} --no-info --section=1 --name=${arg_NAME}
            "--version-string=${target} (qsmf) ${PROJECT_VERSION}" ${include_args}
            --output=${page} ${prog}
    COMMAND ${QSMF_GZIP} -9nf ${page}
    DEPENDS ${target} ${include_dep}
    VERBATIM
    COMMENT "help2man: ${target}.1")
  add_custom_target(${target}_man ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
endfunction()

function(qsmf_install_data)
  if(NOT QSMF_INSTALL)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "DESTINATION;COMPONENT" "")
  if(NOT arg_COMPONENT)
    set(arg_COMPONENT tools)
  endif()
  foreach(item IN LISTS arg_UNPARSED_ARGUMENTS)
    get_filename_component(path ${item} ABSOLUTE)
    if(IS_DIRECTORY ${path})
      install(DIRECTORY ${path} DESTINATION ${QSMF_INSTALL_DATADIR}/${arg_DESTINATION}
              COMPONENT ${arg_COMPONENT})
    else()
      install(FILES ${path} DESTINATION ${QSMF_INSTALL_DATADIR}/${arg_DESTINATION}
              COMPONENT ${arg_COMPONENT})
    endif()
  endforeach()
endfunction()

# qsmf_install_system_file(<file> KIND etc|systemd [RENAME <name>] [CONFIGURE])
#   A file for /etc/qsmf or the systemd unit directory. Both depend on the prefix the install
#   runs with (cmake --install --prefix, or cpack's /usr), not the one configured, so the
#   destination is chosen at install time, as GNUInstallDirs would for that prefix:
#     prefix /usr:  /etc/qsmf  and /lib/systemd/system (Debian 12's unit directory)
#     otherwise:    <prefix>/etc/qsmf and <prefix>/lib/systemd/system
#   CONFIGURE replaces @QSMF_BINDIR@ (the install-time <prefix>/bin) and @QSMF_CONFDIR@ (the
#   etc/qsmf directory above) in the file.
function(qsmf_install_system_file file)
  if(NOT QSMF_INSTALL)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 arg "CONFIGURE" "KIND;RENAME" "")
  get_filename_component(path ${file} ABSOLUTE)
  if(NOT arg_RENAME)
    get_filename_component(arg_RENAME ${file} NAME)
  endif()
  if(arg_KIND STREQUAL "etc")
    set(usr_dir "/etc/qsmf")
    set(rel_dir "etc/qsmf")
  elseif(arg_KIND STREQUAL "systemd")
    set(usr_dir "/lib/systemd/system")
    set(rel_dir "lib/systemd/system")
  else()
    message(FATAL_ERROR "qsmf_install_system_file(${file}): KIND is etc or systemd")
  endif()
  # (install scripts run with old policies: no if(TRUE) in them.)
  set(configure "")
  set(src "${path}")
  if(arg_CONFIGURE)
    set(src "${CMAKE_BINARY_DIR}/qsmf-configured/${arg_RENAME}")
    set(configure "
    set(QSMF_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    set(QSMF_CONFDIR \"\${CMAKE_INSTALL_PREFIX}/etc/qsmf\")
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/\")
      set(QSMF_BINDIR \"/${CMAKE_INSTALL_BINDIR}\")
    endif()
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\" OR CMAKE_INSTALL_PREFIX STREQUAL \"/\")
      set(QSMF_CONFDIR \"/etc/qsmf\")
    endif()
    configure_file(\"${path}\" \"${src}\" @ONLY)")
  endif()
  install(CODE "
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\" OR CMAKE_INSTALL_PREFIX STREQUAL \"/\")
      set(_qsmf_dest \"${usr_dir}\")
    else()
      set(_qsmf_dest \"\${CMAKE_INSTALL_PREFIX}/${rel_dir}\")
    endif()${configure}
    file(INSTALL DESTINATION \"\${_qsmf_dest}\" TYPE FILE RENAME \"${arg_RENAME}\"
         PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ FILES \"${src}\")
    " COMPONENT tools)
endfunction()

# Writes the CMake and pkg-config package files; deferred to the end of the top-level directory.
function(qsmf_install_package_files)
  if(NOT QSMF_INSTALL)
    return()
  endif()
  get_property(host_libs GLOBAL PROPERTY QSMF_INSTALLED_HOST_LIBS)
  get_property(deps GLOBAL PROPERTY QSMF_INSTALLED_DEPENDENCIES)
  if(deps)
    list(REMOVE_DUPLICATES deps)
  endif()
  set(QSMF_FIND_DEPENDENCIES "")
  foreach(d IN LISTS deps)
    string(APPEND QSMF_FIND_DEPENDENCIES "  find_dependency(${d})\n")
  endforeach()
  set(QSMF_HOST_SYSTEM_NAME ${CMAKE_SYSTEM_NAME})
  set(QSMF_HOST_SYSTEM_PROCESSOR ${CMAKE_SYSTEM_PROCESSOR})

  install(EXPORT qsmf-targets NAMESPACE qsmf:: DESTINATION ${QSMF_INSTALL_CMAKEDIR}
          FILE qsmf-targets.cmake COMPONENT dev)
  if(host_libs)
    install(EXPORT qsmf-host-targets NAMESPACE qsmf:: DESTINATION ${QSMF_INSTALL_CMAKEDIR}
            FILE qsmf-host-targets.cmake COMPONENT dev)
  endif()
  set(gen ${CMAKE_BINARY_DIR}/qsmf-package)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qsmfConfig.cmake.in
    ${gen}/qsmfConfig.cmake INSTALL_DESTINATION ${QSMF_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${gen}/qsmfConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${gen}/qsmfConfig.cmake ${gen}/qsmfConfigVersion.cmake
          DESTINATION ${QSMF_INSTALL_CMAKEDIR} COMPONENT dev)

  # The toolchain files, for a user's cross build (Cortex-M firmware, arm64 Linux).
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi.cmake
                ${PROJECT_SOURCE_DIR}/cmake/aarch64-linux-gnu.cmake
          DESTINATION ${QSMF_INSTALL_DATADIR}/toolchains COMPONENT dev)

  # pkg-config: the prefix is found from the .pc file's own directory.
  file(RELATIVE_PATH QSMF_PC_UP_SHARE /${CMAKE_INSTALL_DATADIR}/pkgconfig /)
  file(RELATIVE_PATH QSMF_PC_UP_LIB /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  set(QSMF_PC_HOST_LIBS "")
  # Dependents before their dependencies, as the linker wants them.
  list(REVERSE host_libs)
  foreach(lib IN LISTS host_libs)
    string(APPEND QSMF_PC_HOST_LIBS " -l${lib}")
  endforeach()
  if("Threads" IN_LIST deps)
    string(APPEND QSMF_PC_HOST_LIBS " -pthread")
  endif()
  # What the package should hold, for tests/package (one "kind value" per line).
  get_property(programs GLOBAL PROPERTY QSMF_INSTALLED_PROGRAMS)
  get_property(header_dirs GLOBAL PROPERTY QSMF_INSTALLED_HEADER_DIRS)
  set(manifest "libdir ${CMAKE_INSTALL_LIBDIR}\n")
  foreach(p IN LISTS programs)
    string(APPEND manifest "program ${p}\n")
  endforeach()
  foreach(lib IN LISTS host_libs)
    string(APPEND manifest "hostlib $<TARGET_FILE_NAME:${lib}>\n")
  endforeach()
  foreach(d IN LISTS header_dirs)
    string(APPEND manifest "headers ${d}\n")
  endforeach()
  if(TARGET qsmf_python_module)  # the python3-qsmf package (cmake/package.cmake)
    string(APPEND manifest "python $<TARGET_FILE_NAME:qsmf_python_module>\n")
  endif()
  file(GENERATE OUTPUT ${gen}/manifest.txt CONTENT "${manifest}")

  configure_file(${PROJECT_SOURCE_DIR}/cmake/qsmf.pc.in ${gen}/qsmf.pc @ONLY)
  install(FILES ${gen}/qsmf.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig COMPONENT dev)
  if(host_libs)
    configure_file(${PROJECT_SOURCE_DIR}/cmake/qsmf-host.pc.in ${gen}/qsmf-host.pc @ONLY)
    install(FILES ${gen}/qsmf-host.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
  endif()
endfunction()
cmake_language(DEFER CALL qsmf_install_package_files)
