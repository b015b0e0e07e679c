# ccache, when it is installed (tools/setup.sh installs it), for every compiler this build runs: the
# host build, the firmware sub-builds (boards/firmware_superbuild.cmake passes QSMF_LAUNCHER on) and
# the fuzz build. base_dir makes the cache hit from any clone of the tree (CI builds in a fresh
# clone elsewhere), and nohashdir lets -g objects hit too; their DWARF then names the directory of
# the build that filled the cache (a debugger then wants `directory`); QSMF_CCACHE=OFF for a
# release build whose debug information must name its own tree.
option(QSMF_CCACHE "Compile through ccache when it is installed" ON)
set(QSMF_LAUNCHER "" CACHE INTERNAL "The compiler launcher every qsmf build uses")
if(QSMF_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(QSMF_CCACHE_PROGRAM ccache)
  if(QSMF_CCACHE_PROGRAM)
    get_filename_component(_qsmf_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
    set(QSMF_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${_qsmf_root} CCACHE_NOHASHDIR=1
                      CCACHE_SLOPPINESS=pch_defines,time_macros ${QSMF_CCACHE_PROGRAM}
        CACHE INTERNAL "The compiler launcher every qsmf build uses")
    set(CMAKE_CXX_COMPILER_LAUNCHER ${QSMF_LAUNCHER})
    set(CMAKE_C_COMPILER_LAUNCHER ${QSMF_LAUNCHER})
  endif()
endif()
