# SPDX-License-Identifier: MIT
# pks-can-teleop: the firmware-like teleoperation loop on CAN (predikcs.h + port/).
include(${CMAKE_SOURCE_DIR}/port/UsePort.cmake)
if(TARGET pks_port_socketcan AND TARGET predikcs)
  add_executable(pks-can-teleop pks_can_teleop.cpp)
  target_compile_options(pks-can-teleop PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
  target_link_libraries(pks-can-teleop PRIVATE predikcs pks_port_socketcan pks_can_link pks_rosbag)
endif()
