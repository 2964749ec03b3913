# SPDX-License-Identifier: MIT
# port/: the port table (include/pks_port.h), the CAN protocol (pure encode/decode), the
# controller's CAN link on the port table, and the Linux SocketCAN port.
# The protocol and the link are freestanding C99 (no OS header, no allocation) so that firmware
# can take them as they are; only socketcan/ talks to Linux.

add_library(pks_can_protocol STATIC can_protocol.c)
target_include_directories(pks_can_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(pks_can_protocol PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

add_library(pks_can_link STATIC can_link.c)
target_link_libraries(pks_can_link PUBLIC pks_can_protocol)
target_compile_options(pks_can_link PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(pks_port_socketcan STATIC socketcan/pks_socketcan.c)
  target_include_directories(pks_port_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/socketcan
                                                       ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(pks_port_socketcan PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
endif()
