# qsmf::registry: the one host table of filters (kind x number type -> parameters with their
# names, units and defaults, the core's checks and a message naming the parameter at fault,
# construction, the start-at-the-first-accepted-sample policy, refusal counting) that every host
# front end builds its filters from: qsmf-filter, the Python module, and the sim and the tuner to
# come. Adding a filter kind touches this library only (issue 18). Host C++, may allocate.
add_library(qsmf_registry STATIC src/kinds.cpp src/refusal.cpp src/make_filter.cpp)
add_library(qsmf::registry ALIAS qsmf_registry)
target_include_directories(qsmf_registry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:include>)
target_link_libraries(qsmf_registry PUBLIC qsmf::core PRIVATE qsmf::hal_host qsmf::warnings)
target_compile_features(qsmf_registry PUBLIC cxx_std_20)
# Position-independent: the Python module links it into a shared object.
set_target_properties(qsmf_registry PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Installed for host users (a host program can offer the same filters by name), and because the
# installed qsmf::sim and qsmf::tune link it.
qsmf_install_library(qsmf_registry HOST)
