# qsmf::core: header-only and freestanding. It includes only the compiler's own <stdint.h>;
# no libstdc++ header, no heap, no exceptions, no RTTI (tests/core/freestanding proves it).
add_library(qsmf_core INTERFACE)
add_library(qsmf::core ALIAS qsmf_core)
# qsmf/version.hpp: the project's version for C++ (version.hpp.in says why it is generated).
set(QSMF_CORE_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include CACHE INTERNAL
    "The core's headers that CMake writes (qsmf/version.hpp)")
configure_file(version.hpp.in ${QSMF_CORE_GENERATED_INCLUDE}/qsmf/version.hpp @ONLY)
target_include_directories(qsmf_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${QSMF_CORE_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:include>)
target_compile_features(qsmf_core INTERFACE cxx_std_20)
# The float filter gives the same bits on the host and on a Cortex-M4F only if no a*b+c is fused
# into an FMA; GCC fuses by default even in ISO C++ mode where the target has FMA (vfma on the
# M4F), so every user of the core gets -ffp-contract=off (clang's default is already "on" within
# a statement only; off makes both compilers agree).
target_compile_options(qsmf_core INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)
qsmf_install_library(qsmf_core GENERATED_INCLUDE ${QSMF_CORE_GENERATED_INCLUDE})
