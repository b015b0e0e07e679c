# Each freestanding hal header compiles on its own with -ffreestanding -nostdinc++ (no libstdc++
# header can be found, so any stray #include <...> of one fails), -fno-exceptions -fno-rtti, and
# the full warning set; instantiate.cpp also instantiates every Channel the node and firmware use.
# Where arm-none-eabi-g++ is installed, the same translation units are compiled for Cortex-M3
# (no FPU) and Cortex-M4F as tests, and the per-frame path's undefined symbols are checked: no
# heap, exceptions or RTTI anywhere; no float/double helper in the fixed-point path on M3; no
# double helper in the float path on M4F.

file(GLOB QSMF_HAL_FREESTANDING_HEADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/hal/include/qsmf/hal/*.hpp)

set(QSMF_HAL_FS_FLAGS -ffreestanding -nostdinc++ -fno-exceptions -fno-rtti)
set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/instantiate.cpp)
foreach(h IN LISTS QSMF_HAL_FREESTANDING_HEADERS)
  get_filename_component(name ${h} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/only_${name}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT
       "#include \"qsmf/hal/${name}.hpp\"\n#include \"qsmf/hal/${name}.hpp\"  // include guard\n")
  list(APPEND srcs ${tu})
endforeach()

add_library(qsmf_hal_freestanding OBJECT ${srcs})
target_link_libraries(qsmf_hal_freestanding PRIVATE qsmf::hal qsmf::warnings)
target_compile_options(qsmf_hal_freestanding PRIVATE ${QSMF_HAL_FS_FLAGS})
# Built by `all`, so a header that is not freestanding breaks the build, not only a test.

find_program(QSMF_ARM_GXX arm-none-eabi-g++)
find_program(QSMF_ARM_NM arm-none-eabi-nm)
if(QSMF_ARM_GXX AND QSMF_ARM_NM)
  set(common -mthumb -std=c++20 -O2 ${QSMF_HAL_FS_FLAGS} -Wall -Wextra -Wpedantic -Wconversion
      -Wsign-conversion -Wdouble-promotion -Wshadow -Werror
      -I${PROJECT_SOURCE_DIR}/core/include -I${PROJECT_SOURCE_DIR}/hal/include)
  set(m3 -mcpu=cortex-m3 -mfloat-abi=soft)
  set(m4 -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16)
  set(m0 -mcpu=cortex-m0 -mfloat-abi=soft)
  # Anywhere: no heap, no exceptions, no RTTI.
  set(no_heap_eh "malloc|free|calloc|realloc|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|__cxa_.*alloc.*|__cxa_throw|__cxa_begin_catch|__gxx_personality.*|_Unwind_.*|_ZTI.*")
  # M3 fixed-point per-frame path: no float or double helper at all.
  set(no_float "${no_heap_eh}|sqrtf?|__aeabi_[fd].*|__aeabi_u?[il]2[fd]|__aeabi_ul2[fd]")
  # M4F float per-frame path: single precision is hardware, so no double helper.
  set(no_double "${no_heap_eh}|sqrt|__aeabi_d.*|__aeabi_u?[il]2d|__aeabi_ul2d|__aeabi_f2d")
  function(qsmf_hal_cross name flags forbid)
    add_test(NAME hal.freestanding_${name}
      COMMAND ${CMAKE_COMMAND} -DCXX=${QSMF_ARM_GXX} -DNM=${QSMF_ARM_NM} "-DFLAGS=${flags}"
        "-DSOURCES=${ARGN}" "-DFORBID=${forbid}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}
        ${QSMF_HAL_CROSS_EXTRA} -P ${CMAKE_CURRENT_SOURCE_DIR}/cross_compile.cmake)
  endfunction()
  # Every header alone and every Channel, for both cores (setup code may use double: it runs once).
  qsmf_hal_cross(cortex-m3 "${m3};${common}" "${no_heap_eh}" ${srcs})
  qsmf_hal_cross(cortex-m4f "${m4};${common}" "${no_heap_eh}" ${srcs})
  # The per-frame path alone.
  qsmf_hal_cross(per_frame_cortex-m3_fixed "${m3};${common};-DQSMF_PER_FRAME_FIXED" "${no_float}"
    ${CMAKE_CURRENT_SOURCE_DIR}/per_frame.cpp)
  qsmf_hal_cross(per_frame_cortex-m4f_float "${m4};${common}" "${no_double}"
    ${CMAKE_CURRENT_SOURCE_DIR}/per_frame.cpp)
  qsmf_hal_cross(per_frame_cortex-m0_fixed "${m0};${common};-DQSMF_PER_FRAME_FIXED" "${no_float}"
    ${CMAKE_CURRENT_SOURCE_DIR}/per_frame.cpp)
  # The checker finds what it is there to find.
  set(QSMF_HAL_CROSS_EXTRA -DEXPECT_FORBIDDEN=ON)
  qsmf_hal_cross(symbol_check_self_test "${m3};${common}" "${no_float}"
    ${CMAKE_CURRENT_SOURCE_DIR}/planted_double.cpp)
endif()
if(NOT (QSMF_ARM_GXX AND QSMF_ARM_NM))
  # tools/setup.sh installs gcc-arm-none-eabi; without it the Cortex-M proof cannot run, and a
  # proof that did not run must not look like one that passed.
  add_test(NAME hal.freestanding_cortex-m
    COMMAND ${CMAKE_COMMAND} -E echo "FAIL: arm-none-eabi-g++/nm not found (tools/setup.sh installs them)")
  set_tests_properties(hal.freestanding_cortex-m PROPERTIES WILL_FAIL FALSE FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
