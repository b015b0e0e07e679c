# tools/vcan: the vcan0 test harness. vcan-run runs a command with a private vcan0 (host network
# namespace, or user-mode Linux where the host kernel has no CAN); qsmf-uml-launch starts UML on
# hosts whose XSAVE area UML 6.1 cannot handle (see uml-fxsave-launch.c); vcan.cmake provides
# qsmf_add_vcan_test() for every tests/ directory (CMake functions are global once defined, and
# tools/ is added before tests/).
add_executable(qsmf-uml-launch uml-fxsave-launch.c)
target_link_libraries(qsmf-uml-launch PRIVATE qsmf::warnings)
set_target_properties(qsmf-uml-launch PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)
include(${CMAKE_CURRENT_SOURCE_DIR}/vcan.cmake)
