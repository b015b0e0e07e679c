# Each freestanding hal header compiles on its own with -ffreestanding -nostdinc++ (no libstdc++
# header can be found, so any stray #include <...> of one fails), -fno-exceptions -fno-rtti, and
# the full warning set; instantiate.cpp also instantiates every Channel the node and firmware use.
# Where arm-none-eabi-g++ is installed, the same translation units are compiled for Cortex-M3
# (no FPU) and Cortex-M4F as tests.

file(GLOB QSMF_HAL_FREESTANDING_HEADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/hal/include/qsmf/hal/*.hpp)
list(FILTER QSMF_HAL_FREESTANDING_HEADERS EXCLUDE REGEX "candump_log\\.hpp$")  # host only

set(QSMF_HAL_FS_FLAGS -ffreestanding -nostdinc++ -fno-exceptions -fno-rtti)
set(srcs ${CMAKE_CURRENT_SOURCE_DIR}/instantiate.cpp)
foreach(h IN LISTS QSMF_HAL_FREESTANDING_HEADERS)
  get_filename_component(name ${h} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/only_${name}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"qsmf/hal/${name}.hpp\"\n")
  list(APPEND srcs ${tu})
endforeach()

add_library(qsmf_hal_freestanding OBJECT ${srcs})
target_link_libraries(qsmf_hal_freestanding PRIVATE qsmf::hal qsmf::warnings)
target_compile_options(qsmf_hal_freestanding PRIVATE ${QSMF_HAL_FS_FLAGS})
# Built by `all`, so a header that is not freestanding breaks the build, not only a test.

find_program(QSMF_ARM_GXX arm-none-eabi-g++)
if(QSMF_ARM_GXX)
  foreach(cpu IN ITEMS "cortex-m3;-mfloat-abi=soft" "cortex-m4;-mfloat-abi=hard;-mfpu=fpv4-sp-d16")
    list(GET cpu 0 mcpu)
    list(SUBLIST cpu 1 -1 fpflags)
    add_test(NAME hal.freestanding_${mcpu}
      COMMAND ${CMAKE_COMMAND}
        -DCXX=${QSMF_ARM_GXX} "-DFLAGS=-mcpu=${mcpu};-mthumb;${fpflags};-std=c++20;-O2;${QSMF_HAL_FS_FLAGS};-Wall;-Wextra;-Wpedantic;-Wconversion;-Wsign-conversion;-Wdouble-promotion;-Wshadow;-Werror;-I${PROJECT_SOURCE_DIR}/core/include;-I${PROJECT_SOURCE_DIR}/hal/include"
        "-DSOURCES=${srcs}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${mcpu}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/cross_compile.cmake)
  endforeach()
endif()
