# SPDX-License-Identifier: MIT
# Included by the CAN tools, tests and fuzzers: makes the port/ targets exist once, whichever
# of them is configured first (the top-level CMakeLists.txt does not list port/).
if(NOT TARGET pks_can_protocol)
  add_subdirectory(${CMAKE_SOURCE_DIR}/port ${CMAKE_BINARY_DIR}/port)
endif()
