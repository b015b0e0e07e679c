# tests/package (issue 12, label "package"): qsmf as another project gets it.
#   package.install            cmake --install into a temporary prefix; the installed qsmf-sim
#                              reads its installed data (fixture qsmf_installed)
#   package.consumer_host      consumer/ with find_package(qsmf): qsmf::core, qsmf::hal and the
#                              host libraries; built and run
#   package.consumer_firmware  the same source cross-compiled for Cortex-M4F with the installed
#                              toolchain file, checked freestanding, run under qemu: same result
#   package.consumer_fetchcontent  FetchContent_Declare(qsmf SOURCE_DIR <this tree>)
#   package.consumer_pkgconfig c++ $(pkg-config --cflags qsmf) ..., and qsmf-host.pc
#   package.deb                cpack -G DEB, contents, versions, lintian, systemd-analyze, the
#                              packaged programs run and the packaged Python module imports
#                              (check_debs.py)
# Only in the GCC, unsanitized builds (the ci preset): the package is made from what ships. An
# ASan build's static libraries cannot be linked by a consumer without ASan, and the clang stage
# would only repeat the same two minutes.
if(QSMF_SANITIZED OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  return()
endif()
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_prefix ${_work}/prefix)
set(_sh ${CMAKE_CURRENT_SOURCE_DIR}/test_consumer.sh)
file(MAKE_DIRECTORY ${_work})

add_test(NAME package.install COMMAND bash ${_sh} install ${CMAKE_BINARY_DIR} ${_prefix})
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP qsmf_installed)

add_test(NAME package.consumer_host COMMAND bash ${_sh} host ${_prefix} ${_work}/host)
set_tests_properties(package.consumer_host PROPERTIES
  FIXTURES_REQUIRED qsmf_installed FIXTURES_SETUP qsmf_consumer_host)

add_test(NAME package.consumer_firmware
  COMMAND bash ${_sh} firmware ${_prefix} ${_work}/firmware ${_work}/host/host.out)
set_tests_properties(package.consumer_firmware PROPERTIES
  FIXTURES_REQUIRED "qsmf_installed;qsmf_consumer_host" LABELS "package;qemu")

add_test(NAME package.consumer_fetchcontent
  COMMAND bash ${_sh} fetchcontent ${PROJECT_SOURCE_DIR} ${_work}/fetchcontent)

add_test(NAME package.consumer_pkgconfig COMMAND bash ${_sh} pkgconfig ${_prefix} ${_work}/pkgconfig)
set_tests_properties(package.consumer_pkgconfig PROPERTIES FIXTURES_REQUIRED qsmf_installed)

add_test(NAME package.deb
  COMMAND ${QSMF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_debs.py --build ${CMAKE_BINARY_DIR}
          --source ${PROJECT_SOURCE_DIR} --work ${_work}/deb --version ${PROJECT_VERSION})

foreach(t install consumer_host consumer_fetchcontent consumer_pkgconfig deb)
  set_property(TEST package.${t} APPEND PROPERTY LABELS package)
endforeach()
set_tests_properties(package.install package.consumer_host package.consumer_firmware
  package.consumer_fetchcontent package.consumer_pkgconfig package.deb PROPERTIES
  TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL:")
