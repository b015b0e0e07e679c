# qsmf::tune: picks F and alpha from a noisy recording alone (hosted C++, may allocate). Depends
# on the core, and on the registry for run_filter (the chosen filter as qsmf-filter runs it); the
# validation against the truth (validate/) also uses the sim's generators.
add_library(qsmf_tune STATIC
  src/mask.cpp
  src/noise.cpp
  src/score.cpp
  src/reference.cpp
  src/steps.cpp
  src/timestamps.cpp
  src/tune.cpp
  src/format.cpp
  src/kalman_ratio.cpp)
add_library(qsmf::tune ALIAS qsmf_tune)
target_include_directories(qsmf_tune PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_tune PUBLIC qsmf::core PRIVATE qsmf::registry qsmf::warnings)
target_compile_features(qsmf_tune PUBLIC cxx_std_20)
# Position-independent: the Python module (tools/python, qsmf.tune) links it into a shared object.
set_target_properties(qsmf_tune PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Installed for host users, and because the installed qsmf::sim links it.
qsmf_install_library(qsmf_tune HOST)

if(EMSCRIPTEN)  # the browser playground takes the tuner alone (tools/web)
  return()
endif()

# Recordings with known truth (the sim's signals, noise and sensors), the oracle and the old rule.
add_library(qsmf_tune_validate STATIC validate/recordings.cpp validate/validate.cpp
                                      validate/auto_recordings.cpp validate/auto_validate.cpp)
add_library(qsmf::tune_validate ALIAS qsmf_tune_validate)
target_include_directories(qsmf_tune_validate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/validate)
target_link_libraries(qsmf_tune_validate PUBLIC qsmf::tune qsmf::sim PRIVATE qsmf::registry qsmf::warnings)

add_executable(qsmf-tune-validate validate/main.cpp)
target_link_libraries(qsmf-tune-validate PRIVATE qsmf::tune_validate qsmf::program qsmf::warnings)

# qsmf::AutoFilter against the truth on changing and stationary recordings (issue 21).
add_executable(qsmf-auto-validate validate/auto_main.cpp)
target_link_libraries(qsmf-auto-validate PRIVATE qsmf::tune_validate qsmf::program qsmf::warnings)
