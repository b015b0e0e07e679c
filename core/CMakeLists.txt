# qsmf::core: header-only and freestanding. It includes only the compiler's own <stdint.h>;
# no libstdc++ header, no heap, no exceptions, no RTTI (tests/core/freestanding proves it).
add_library(qsmf_core INTERFACE)
add_library(qsmf::core ALIAS qsmf_core)
target_include_directories(qsmf_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(qsmf_core INTERFACE cxx_std_20)
