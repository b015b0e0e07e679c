# ccache, when it is installed (tools/setup.sh installs it), for every compiler this build runs: the
# host build, the firmware sub-builds (boards/firmware_superbuild.cmake passes QSMF_CCACHE on, and
# they include this file too) and the fuzz build. base_dir makes the cache hit from any clone of
# the tree (CI builds in a fresh clone elsewhere), and nohashdir lets -g objects hit too; their
# DWARF then names the directory of the build that filled the cache (a debugger then wants
# `directory`); QSMF_CCACHE=OFF for a release build whose debug information must name its own tree.
option(QSMF_CCACHE "Compile through ccache when it is installed" ON)
if(QSMF_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(QSMF_CCACHE_PROGRAM ccache)
  if(QSMF_CCACHE_PROGRAM)
    get_filename_component(_qsmf_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
    set(_qsmf_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${_qsmf_root} CCACHE_NOHASHDIR=1
                       CCACHE_SLOPPINESS=pch_defines,time_macros ${QSMF_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${_qsmf_launcher})
    set(CMAKE_C_COMPILER_LAUNCHER ${_qsmf_launcher})
  endif()
endif()
