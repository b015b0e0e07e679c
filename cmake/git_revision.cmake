# cmake -DSOURCE_DIR=<qsmf's source tree> -DGIT=<git or empty> -DOUT=<header> -P git_revision.cmake
# Run at every build (hal/host/CMakeLists.txt, target qsmf_git_revision), not at configure time:
# a commit or an edit changes the revision without re-running CMake. Writes OUT as
#   #define QSMF_GIT_REVISION "<git describe --always --dirty>"
# or "" when SOURCE_DIR is not the top of a git checkout: a tarball unpacked inside some other
# repository (or qsmf copied into a user's project) would otherwise print that repository's
# revision as qsmf's. OUT is rewritten only when its text changes, so a build at the same
# revision compiles nothing and a new one compiles the one file that includes it.
set(rev "")
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse --show-toplevel
                  OUTPUT_VARIABLE top RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(rc EQUAL 0 AND NOT top STREQUAL "")
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SOURCE_DIR}" src)
    if(top STREQUAL src)
      execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} describe --always --dirty
                      OUTPUT_VARIABLE rev RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE
                      ERROR_QUIET)
      if(NOT rc EQUAL 0)
        set(rev "")
      endif()
    endif()
  endif()
endif()
# A tag name may hold characters a C string literal would not take as they are ('"' among them).
string(REGEX REPLACE "[^A-Za-z0-9._+/-]" "" rev "${rev}")
string(CONCAT text
       "// Written by cmake/git_revision.cmake at build time: the revision qsmf's programs print.\n"
       "#define QSMF_GIT_REVISION \"${rev}\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
