# qsmf::sim: signal and noise generators, scenarios, metrics, the comparison bank, cycle budgets and
# the HIL driver. Host only. The qsmf-sim program lives in cli/.
add_library(qsmf_sim STATIC
  src/text.cpp
  src/recording.cpp
  src/signal.cpp
  src/noise.cpp
  src/scenario.cpp
  src/trace.cpp
  src/metrics.cpp
  src/filters.cpp
  src/evaluate.cpp
  src/budget.cpp)
# qsmf::hal for the sensor codecs: the sim decodes its frames exactly as the node does;
# qsmf::hal_host for the escaping of untrusted text in the recording reader's messages.
add_library(qsmf::sim ALIAS qsmf_sim)
target_include_directories(qsmf_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_sim PUBLIC qsmf::core qsmf::hal qsmf::hal_host PRIVATE qsmf::registry qsmf::tune qsmf::warnings)
target_compile_features(qsmf_sim PUBLIC cxx_std_20)
# The source tree's scenarios and budgets, for the tests and for qsmf-sim in its build tree
# (never exported: an installed qsmf::sim must not point into a source tree).
target_compile_definitions(qsmf_sim PUBLIC $<BUILD_INTERFACE:QSMF_SIM_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}">)

# qsmf::sim_hil: the hardware-in-the-loop driver (SocketCAN through hal/linux, qsmf-node replay).
add_library(qsmf_sim_hil STATIC src/hil.cpp)
add_library(qsmf::sim_hil ALIAS qsmf_sim_hil)
target_link_libraries(qsmf_sim_hil PUBLIC qsmf::sim qsmf::hal_host qsmf::hal_linux PRIVATE qsmf::warnings)
find_package(Threads REQUIRED)
target_link_libraries(qsmf_sim_hil PRIVATE Threads::Threads)
# Installed for host users: the recording reader, scenarios, metrics (qsmf::sim) and the HIL
# driver (qsmf::sim_hil).
qsmf_install_library(qsmf_sim HOST)
qsmf_install_library(qsmf_sim_hil HOST DEPENDS Threads)

add_executable(qsmf-sim cli/main.cpp cli/data_dir.cpp)
target_link_libraries(qsmf-sim PRIVATE qsmf::sim qsmf::sim_hil qsmf::program qsmf::warnings)
# An installed qsmf-sim finds its data relative to itself: bin/../share/qsmf/sim (data_dir.hpp).
file(RELATIVE_PATH _qsmf_sim_data_rel /${CMAKE_INSTALL_BINDIR} /${QSMF_INSTALL_DATADIR}/sim)
target_compile_definitions(qsmf-sim PRIVATE QSMF_SIM_INSTALLED_DATA="${_qsmf_sim_data_rel}")
qsmf_install_program(qsmf-sim NAME "simulate impulsive sensor noise and score qsmf against other filters")
qsmf_install_data(scenarios budgets.txt DESTINATION sim)
# The HIL mode runs qsmf-node (next to qsmf-sim in <build>/bin by default).
add_dependencies(qsmf-sim qsmf-node)

# The step driver that the callgrind budget check runs (one filter and policy per process).
add_executable(qsmf-sim-steps cli/steps.cpp)
target_link_libraries(qsmf-sim-steps PRIVATE qsmf::sim qsmf::warnings)
add_subdirectory(registry)
add_subdirectory(tune)
