# SPDX-License-Identifier: MIT
# fuzz_can_decoders: the CAN decoders and the controller's receive path (port/), fed frames of
# any identifier, length and flags. Seeds: one valid frame of each message and a few near misses.
include(${CMAKE_SOURCE_DIR}/port/UsePort.cmake)
pks_add_fuzzer(NAME fuzz_can_decoders SOURCES fuzz_can_decoders.c LIBS pks_can_link pks_can_protocol
               CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus SECONDS ${PKS_FUZZ_SECONDS})
# Every harness joins pks_fuzzers, the target `make fuzz` builds.
if(NOT TARGET pks_fuzzers)
  add_custom_target(pks_fuzzers)
endif()
if(TARGET fuzz_can_decoders)
  add_dependencies(pks_fuzzers fuzz_can_decoders)
endif()
