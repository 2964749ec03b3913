# SPDX-License-Identifier: MIT
# pks-can-drive-sim (simulated joint drives on a CAN interface) and pks-can-frame (frames of
# the protocol in cansend's syntax). Linux only: they run on SocketCAN.
include(${CMAKE_SOURCE_DIR}/port/UsePort.cmake)
if(TARGET pks_port_socketcan)
  add_executable(pks-can-drive-sim pks_can_drive_sim.cpp)
  target_compile_options(pks-can-drive-sim PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
  target_link_libraries(pks-can-drive-sim PRIVATE pks_port_socketcan pks_can_protocol pks_robots)
endif()
add_executable(pks-can-frame pks_can_frame.cpp)
target_compile_options(pks-can-frame PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
target_link_libraries(pks-can-frame PRIVATE pks_can_protocol)
