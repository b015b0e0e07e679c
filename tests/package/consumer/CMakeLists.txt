# A tiny project that uses qsmf the way a user's would (tests/package, issue 12). One source,
# consumer.cpp, built three ways:
#   host (default):      find_package(qsmf CONFIG REQUIRED) from an installed qsmf; links
#                        qsmf::core and qsmf::hal (qsmf-consumer) and the host libraries
#                        (qsmf-consumer-host: qsmf::hal_host, qsmf::hal_linux; qsmf-consumer-sim:
#                        qsmf::sim's recording reader);
#   firmware:            the same with a Cortex-M toolchain file (cross build): qsmf-consumer.elf
#                        for mps2-an386, linked with -nostdlib (no libc, libm or heap);
#   QSMF_CONSUMER_FETCHCONTENT=ON: FetchContent_Declare(qsmf SOURCE_DIR ${QSMF_SOURCE_DIR}).
cmake_minimum_required(VERSION 3.25)
project(qsmf_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(QSMF_CONSUMER_FETCHCONTENT "Take qsmf from its source tree with FetchContent" OFF)
if(QSMF_CONSUMER_FETCHCONTENT)
  include(FetchContent)
  FetchContent_Declare(qsmf SOURCE_DIR ${QSMF_SOURCE_DIR})
  FetchContent_MakeAvailable(qsmf)
elseif(CMAKE_CROSSCOMPILING)
  find_package(qsmf 0.1 CONFIG REQUIRED COMPONENTS core hal)
else()
  find_package(qsmf 0.1 CONFIG REQUIRED COMPONENTS core hal host)
endif()

set(warnings -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wdouble-promotion -Werror)
# What consumer.cpp expects qsmf/version.hpp to say: the version the package file states.
set(expect_version "")
if(NOT QSMF_CONSUMER_FETCHCONTENT)
  set(expect_version QSMF_CONSUMER_EXPECT_MAJOR=${qsmf_VERSION_MAJOR}
      QSMF_CONSUMER_EXPECT_MINOR=${qsmf_VERSION_MINOR} QSMF_CONSUMER_EXPECT_PATCH=${qsmf_VERSION_PATCH})
endif()
if(CMAKE_CROSSCOMPILING)
  add_executable(qsmf-consumer consumer.cpp fw_start.cpp)
  set_target_properties(qsmf-consumer PROPERTIES SUFFIX .elf)
  target_compile_options(qsmf-consumer PRIVATE ${warnings} -ffreestanding -fno-exceptions
                         -fno-rtti -fno-threadsafe-statics -ffunction-sections -fdata-sections
                         -fno-tree-loop-distribute-patterns)
  target_link_options(qsmf-consumer PRIVATE -nostdlib -nostartfiles -Wl,--gc-sections
                      -T${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld)
  target_link_libraries(qsmf-consumer PRIVATE qsmf::core qsmf::hal gcc)
  target_compile_definitions(qsmf-consumer PRIVATE ${expect_version})
else()
  add_executable(qsmf-consumer consumer.cpp host_main.cpp)
  target_compile_options(qsmf-consumer PRIVATE ${warnings})
  target_link_libraries(qsmf-consumer PRIVATE qsmf::core qsmf::hal)
  target_compile_definitions(qsmf-consumer PRIVATE ${expect_version})
  add_executable(qsmf-consumer-host host_libs.cpp)
  target_compile_options(qsmf-consumer-host PRIVATE ${warnings})
  target_link_libraries(qsmf-consumer-host PRIVATE qsmf::hal_host qsmf::hal_linux)
  if(NOT QSMF_CONSUMER_FETCHCONTENT)  # (from source it would build the whole simulator)
    add_executable(qsmf-consumer-sim host_sim.cpp)
    target_compile_options(qsmf-consumer-sim PRIVATE ${warnings})
    target_link_libraries(qsmf-consumer-sim PRIVATE qsmf::sim)
  endif()
endif()
