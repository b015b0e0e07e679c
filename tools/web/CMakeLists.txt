# tools/web: the browser playground. Built by the preset `wasm` (Debian's emscripten); the page
# and its module go to build/wasm/web/, which any static web server can serve (tools/web/serve.sh).
# The module is the library itself: the core filters and comparators through the host registry,
# the tuner, qsmf-filter's own option and input readers and the candump/DBC readers, so that the
# page's numbers are the command-line tools' bits (tests/web checks it in a browser).
add_subdirectory(${PROJECT_SOURCE_DIR}/hal/host ${CMAKE_BINARY_DIR}/hal/host)
add_subdirectory(${PROJECT_SOURCE_DIR}/sim/registry ${CMAKE_BINARY_DIR}/sim/registry)
add_subdirectory(${PROJECT_SOURCE_DIR}/sim/tune ${CMAKE_BINARY_DIR}/sim/tune)

# What the page reads its input with: the shared recording reader (qsmf::sim's recording.cpp and
# text.cpp) and qsmf-filter's option and line readers, compiled from their own sources.
add_library(qsmf_web_readers STATIC
  ${PROJECT_SOURCE_DIR}/sim/src/recording.cpp
  ${PROJECT_SOURCE_DIR}/sim/src/text.cpp
  ${PROJECT_SOURCE_DIR}/tools/qsmf-filter/options.cpp
  ${PROJECT_SOURCE_DIR}/tools/qsmf-filter/input_lines.cpp
  ${PROJECT_SOURCE_DIR}/tools/qsmf-filter/filter_runner.cpp
  ${PROJECT_SOURCE_DIR}/tools/qsmf-filter/dbc_range_note.cpp)
target_include_directories(qsmf_web_readers PUBLIC ${PROJECT_SOURCE_DIR}/sim/include
                           ${PROJECT_SOURCE_DIR}/tools/qsmf-filter)
target_link_libraries(qsmf_web_readers PUBLIC qsmf::core qsmf::registry qsmf::hal_host
                      qsmf::program PRIVATE qsmf::warnings)

add_executable(qsmf_web src/playground.cpp)
target_link_libraries(qsmf_web PRIVATE qsmf_web_readers qsmf::tune qsmf::registry qsmf::warnings)
set_target_properties(qsmf_web PROPERTIES OUTPUT_NAME qsmf RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR}/web SUFFIX ".js")
# One file (the wasm inlined), so the page works from file:// as well as from any static server.
target_link_options(qsmf_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createQsmf
                    -sALLOW_MEMORY_GROWTH=1 -sSINGLE_FILE=1 -sENVIRONMENT=web,worker,node
                    -fexceptions)
# emcc's JavaScript optimizer needs Debian's node-acorn (/usr/share/nodejs), which a nodejs not
# built by Debian (NodeSource's, as on some machines) does not look for by itself.
set_property(TARGET qsmf_web PROPERTY RULE_LAUNCH_LINK
             "${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs")
target_compile_options(qsmf_web_readers PRIVATE -fexceptions)
target_compile_options(qsmf_web PRIVATE -fexceptions)

# The page and uPlot (from the npm registry, pinned by package-lock.json; copied into the build,
# never loaded from a CDN).
set(_web_out ${CMAKE_BINARY_DIR}/web)
set(_npm ${CMAKE_CURRENT_BINARY_DIR}/npm)  # npm works in the build tree, never in the sources
set(_uplot ${_npm}/node_modules/uplot/dist)
add_custom_command(
  OUTPUT ${_uplot}/uPlot.iife.min.js ${_uplot}/uPlot.min.css
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_npm}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${_npm}
  COMMAND npm ci --no-audit --no-fund --silent
  WORKING_DIRECTORY ${_npm}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: uPlot for the playground"
  VERBATIM)
set(_page_files index.html app.js style.css)
set(_page_outputs "")
foreach(f IN LISTS _page_files)
  add_custom_command(OUTPUT ${_web_out}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/page/${f} ${_web_out}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/${f} VERBATIM)
  list(APPEND _page_outputs ${_web_out}/${f})
endforeach()
add_custom_command(OUTPUT ${_web_out}/uPlot.iife.min.js ${_web_out}/uPlot.min.css
                   COMMAND ${CMAKE_COMMAND} -E copy ${_uplot}/uPlot.iife.min.js ${_uplot}/uPlot.min.css
                           ${_web_out}
                   DEPENDS ${_uplot}/uPlot.iife.min.js ${_uplot}/uPlot.min.css VERBATIM)
add_custom_target(qsmf_web_page ALL DEPENDS ${_page_outputs} ${_web_out}/uPlot.iife.min.js
                  ${_web_out}/uPlot.min.css)

# The page in a real browser against the native tools (tests/web/test_playground.py): headless
# Chromium through Selenium, and qsmf-filter/qsmf-tune from the ci build.
set(QSMF_NATIVE_BIN ${PROJECT_SOURCE_DIR}/build/ci/bin CACHE PATH
    "Where the native qsmf-filter and qsmf-tune are, for the browser test")
add_test(NAME web.playground
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/web/test_playground.py --web ${_web_out}
                 --bin ${QSMF_NATIVE_BIN})
set_tests_properties(web.playground PROPERTIES LABELS browser TIMEOUT 900)
