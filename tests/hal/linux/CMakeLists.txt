# tests/hal/linux: the SocketCAN backend (hal/linux) on a real vcan0 (label vcan): the hygiene
# list, and Bus::send under ENOBUFS/EAGAIN/EINTR. The binaries run whole inside vcan-run.
add_executable(test_socketcan_vcan test_socketcan_vcan.cpp)
target_link_libraries(test_socketcan_vcan PRIVATE qsmf::hal_linux GTest::gtest_main qsmf::warnings)
qsmf_add_vcan_test(NAME vcan_socketcan_backend TIMEOUT 120 COMMAND $<TARGET_FILE:test_socketcan_vcan>)

# The test interposes write() (and nanosleep, to record the pauses) in its own executable, since
# vcan never refuses a frame by itself.
add_executable(test_socketcan_enobufs test_socketcan_enobufs.cpp)
target_link_libraries(test_socketcan_enobufs PRIVATE qsmf::hal_linux GTest::gtest_main qsmf::warnings
                      ${CMAKE_DL_LIBS})
qsmf_add_vcan_test(NAME vcan_socketcan_enobufs TIMEOUT 120 COMMAND $<TARGET_FILE:test_socketcan_enobufs>)
